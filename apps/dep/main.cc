#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"DEP: autonomous UAV exploration of dynamic environments"};
  CLI11_PARSE(app, argc, argv);
  return 0;
}
