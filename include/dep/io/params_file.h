#pragma once
/// @file Params files (YAML) and `--set key=value` overrides to and from a flat dep::ParamSet, and
/// the JSON text of a ParamSet for metrics.json. The format is described in docs/params-file.md.

#include <filesystem>
#include <string>

#include "dep/planning/param_set.h"

namespace dep {

/// Reads a YAML params file into a flat ParamSet: nested maps become dotted keys
/// ("dep.gain.range_m"; a key may itself be dotted, "dep.gain: {range_m: 3}"), scalars are kept as
/// their text, and sequences of scalars become bracketed comma-separated lists ("[1, 2, 3]")
/// readable by ParamSet::get(std::vector<double>*). Each value's source is "<file>:<line>" (the
/// line of its key, 1-based). Key segments are letters, digits, '_' and '-'. A file holding only
/// comments gives an empty set; an empty map ("dep: {}") adds nothing. Throws ConfigError naming
/// the file (and line where there is one) for a missing or unreadable file, malformed YAML, more
/// than one document, a top level that is not a map, a bad key, a null value, a sequence holding
/// maps or sequences, a list item containing ',', a duplicate key (also across spellings: "a: {b:
/// 1}" and "a.b: 2"), or a key that is both a value and a group ("a: 1" and "a.b: 2").
[[nodiscard]] ParamSet loadParamsFile(const std::filesystem::path& file);

/// Parses one "key=value" override (e.g. from `--set` on the command line) into `params`, with
/// source "command line"; an existing key is replaced. Spaces around key and value are ignored;
/// the value is the text after the first '='. Throws ConfigError for a malformed item: no '=', a
/// bad key (segments of letters, digits, '_', '-' joined by '.'), an empty value, or a key that
/// would be both a value and a group with a key already in `params`.
void applyParamOverride(ParamSet& params, const std::string& key_equals_value);

/// A JSON object text (2-space indented, no trailing newline) of `params` as a nested object:
/// dotted keys are split into nested objects, keys sorted at every level. Values: "true"/"false"
/// become booleans; decimal numbers (e.g. "3", "-0.5", "1e3") become numbers (integers print
/// without a fraction, others in the shortest form that reads back to the same double, so equal
/// inputs give identical text); bracketed lists "[...]", and unbracketed comma-separated lists
/// whose items are all numbers, become arrays (items typed as above); any other text is a string.
/// A key that is both a value and a group (possible only through ParamSet::set) keeps its dotted
/// children flat beside it ("a": 1, "a.b": 2). Does not mark keys used.
[[nodiscard]] std::string paramSetToJson(const ParamSet& params);

}  // namespace dep
