# Writes OUTPUT: a C++ file holding every DIR/*.yaml as a raw string literal (run by CMake -P at
# build time; re-run whenever one of the files changes).
file(GLOB files ${DIR}/*.yaml)
list(SORT files)
set(delim "DEP_YAML_")
set(body "")
set(count 0)
foreach(f IN LISTS files)
  get_filename_component(stem ${f} NAME_WE)
  file(READ ${f} text)
  string(FIND "${text}" ")${delim}\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${f} contains the raw-string delimiter )${delim}\"")
  endif()
  string(APPEND body "    {\"${stem}\", R\"${delim}(${text})${delim}\"},\n")
  math(EXPR count "${count} + 1")
endforeach()
file(WRITE ${OUTPUT}.tmp
"// Generated from scenarios/*.yaml by src/io/embed_scenarios.cmake: do not edit.
#include \"embedded_scenarios.h\"

namespace dep::detail {
namespace {
constexpr EmbeddedScenario kScenarios[] = {
${body}    {\"\", \"\"},
};
}  // namespace

std::span<const EmbeddedScenario> embeddedScenarios() { return {kScenarios, ${count}}; }

}  // namespace dep::detail
")
# Only touch the output when it changed, so unrelated edits do not rebuild the library.
file(COPY_FILE ${OUTPUT}.tmp ${OUTPUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUTPUT}.tmp)
