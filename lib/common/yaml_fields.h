#pragma once
/// @file
/// YAML parameter files: a map of named fields (numbers, integers,
/// true/false, words, or a block of their own), each bound to a
/// member of a parameter struct, validated as it is read so that every error
/// is one line naming the file, the line, the field and the value:
///   "data/params/x.yaml:4: d_0 must be a finite number > 0, got -0.3"

#include <functional>
#include <ostream>
#include <string>
#include <variant>
#include <vector>

namespace YAML {
class Node;
}  // namespace YAML

namespace unveil {

/// A field whose value is a structure of its own (a map or a list): read and
/// written by the owner of the struct. `read` gets the value's node and the
/// file's path (for YamlReader) and throws InputError; `write` writes the
/// value's lines after "name:\n", each indented by two spaces.
struct YamlBlock {
  std::function<void(const YAML::Node& value, const std::string& path)> read;
  std::function<void(std::ostream& out)> write;
};

/// One field of a file, bound to where its value goes. A std::string is a
/// plain word (a model's name, say).
struct YamlField {
  const char* name;
  std::variant<double*, int*, bool*, std::string*, const YamlBlock*> target;
};

/// Reads the flat map in `path` into `fields` (absent fields keep their
/// values). `validate` throws InputError whose message starts with the
/// offending field's name; it is called after each field is read and once at
/// the end. Throws InputError for an unreadable file, bad YAML, an unknown
/// field, a non-numeric or non-integral value (or not true/false for a bool
/// field), a value `validate` refuses, or
/// a missing field named in `required`.
void ReadYamlFields(const std::string& path, const std::vector<YamlField>& fields,
                    const std::function<void()>& validate,
                    const std::vector<std::string>& required = {});

/// A number as the files spell it: the shortest text that reads back to the
/// same double (as the field tables write it), ±inf as YAML's ±.inf.
std::string YamlNumber(double value);

/// Writes `fields` as a YAML map (doubles round-trip exactly: YamlNumber()).
void WriteYamlFields(const std::string& path, const std::vector<YamlField>& fields);

}  // namespace unveil
