#include "lib/common/yaml_fields.h"

#include <cmath>
#include <fstream>

#include <yaml-cpp/yaml.h>

#include "lib/common/check.h"
#include "lib/common/field_table.h"
#include "lib/common/yaml_reader.h"

namespace unveil {
namespace {

std::string Where(const std::string& path, const YAML::Node& node) {
  return path + ":" + std::to_string(node.Mark().line + 1);
}

}  // namespace

void ReadYamlFields(const std::string& path, const std::vector<YamlField>& fields,
                    const std::function<void()>& validate,
                    const std::vector<std::string>& required) {
  const YAML::Node root = LoadYamlFile(path, "parameter file");
  UNVEIL_THROW_UNLESS(root.IsMap() || (root.IsNull() && required.empty()),
                      path << ": expected a map of parameter fields");
  for (const std::string& name : required) {
    UNVEIL_THROW_UNLESS(root[name].IsDefined(), path << ": missing field '" << name << "'");
  }
  for (const auto& entry : root) {
    // A key that is a map or a list ("? {a: 1}": fuzzing found it) is no
    // field name; as<std::string>() would throw yaml-cpp's own exception.
    UNVEIL_THROW_UNLESS(entry.first.IsScalar(), Where(path, entry.first) << ": a field name must be a plain word");
    const std::string key = entry.first.Scalar();
    const YamlField* field = nullptr;
    for (const YamlField& f : fields) {
      if (key == f.name) field = &f;
    }
    UNVEIL_THROW_UNLESS(field != nullptr,
                        Where(path, entry.first) << ": unknown field '" << key << "'");
    const YAML::Node& value = entry.second;
    if (std::holds_alternative<const YamlBlock*>(field->target)) {
      std::get<const YamlBlock*>(field->target)->read(value, path);
    } else {
      const bool is_int = std::holds_alternative<int*>(field->target);
      const bool is_bool = std::holds_alternative<bool*>(field->target);
      const bool is_word = std::holds_alternative<std::string*>(field->target);
      const char* expected = is_bool ? "true or false" : is_int ? "an integer" : is_word ? "a word" : "a number";
      UNVEIL_THROW_UNLESS(value.IsScalar(), Where(path, value) << ": " << key << ": expected " << expected);
      try {
        if (is_bool) {
          *std::get<bool*>(field->target) = value.as<bool>();
        } else if (is_int) {
          *std::get<int*>(field->target) = value.as<int>();
        } else if (is_word) {
          *std::get<std::string*>(field->target) = value.Scalar();
        } else {
          *std::get<double*>(field->target) = value.as<double>();
        }
      } catch (const YAML::Exception&) {
        UNVEIL_THROW_UNLESS(false, Where(path, value) << ": " << key << ": expected " << expected << ", got '"
                                                      << value.Scalar() << "'");
      }
    }
    // Validate as each field is read, so the error carries its line. An
    // error about another field (invalid in the base) is left for the end.
    try {
      validate();
    } catch (const InputError& e) {
      if (e.message().rfind(key + " ", 0) == 0) RethrowWithContext(e, Where(path, value) + ": ");
    }
  }
  try {
    validate();
  } catch (const InputError& e) {
    RethrowWithContext(e, path + ": ");
  }
}

std::string YamlNumber(double value) {
  if (std::isinf(value)) return value < 0 ? "-.inf" : ".inf";
  return FormatNumber(value, 0);  // the shortest text that reads back to the same double
}

void WriteYamlFields(const std::string& path, const std::vector<YamlField>& fields) {
  std::ofstream out(path);
  UNVEIL_THROW_UNLESS(out.good(), path << ": cannot open for writing");
  for (const YamlField& field : fields) {
    if (std::holds_alternative<const YamlBlock*>(field.target)) {
      out << field.name << ":\n";
      std::get<const YamlBlock*>(field.target)->write(out);
      continue;
    }
    out << field.name << ": ";
    if (std::holds_alternative<bool*>(field.target)) {
      out << (*std::get<bool*>(field.target) ? "true" : "false");
    } else if (std::holds_alternative<std::string*>(field.target)) {
      out << *std::get<std::string*>(field.target);
    } else if (std::holds_alternative<int*>(field.target)) {
      out << *std::get<int*>(field.target);
    } else {
      out << YamlNumber(*std::get<double*>(field.target));
    }
    out << '\n';
  }
  UNVEIL_THROW_UNLESS(out.good(), path << ": write failed");
}

}  // namespace unveil
