#pragma once
/// @file
/// The one writer of tables: every CSV and JSON record an unveil program
/// writes goes through a field table, so that names, units, precision and
/// the spelling of the special values agree everywhere.
///
/// A record type R gets one table, a list of Field<R> (name, unit,
/// precision, how to read the value); each output is a selection of columns
/// from it by name. The spellings, the same in every file:
///
/// | value      | CSV cell     | JSON            |
/// | ---        | ---          | ---             |
/// | missing    | empty        | null            |
/// | +∞ / −∞    | inf / -inf   | "inf" / "-inf"  |
/// | NaN        | nan          | "nan"           |
/// | flag       | 1 / 0        | true / false    |
/// | number     | shortest text that reads back to the same double (precision 0), or that many significant digits |
///
/// JSON has no infinity (nlohmann-json would write null, which here means
/// missing): hence the strings, which Python's float() reads.

#include <fstream>
#include <functional>
#include <iosfwd>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

namespace unveil {

/// One value of a record's field.
using FieldValue = std::variant<std::monostate, bool, long long, double, std::string>;
inline constexpr std::monostate kMissing{};

template <typename Record>
struct Field {
  std::string name;
  std::string unit;  ///< SI, "" for counts, flags and text
  int precision{0};  ///< significant digits of a number; 0: exact (round-trip)
  std::function<FieldValue(const Record&)> get;
};

template <typename Record>
using FieldTable = std::vector<Field<Record>>;

/// `value` as a CSV cell (quoted when it holds a comma, a quote or a newline).
std::string FormatCsvCell(const FieldValue& value, int precision);
/// `value` as JSON.
nlohmann::ordered_json ToJson(const FieldValue& value, int precision);
/// A number as JSON, spelled as the tables spell it (±inf as strings): for
/// JSON members written outside a field table (parameters).
inline nlohmann::ordered_json JsonNumber(double value) { return ToJson(FieldValue(value), 0); }
/// A number's text: the shortest that reads back to `value`, or `precision`
/// significant digits; inf, -inf, nan.
std::string FormatNumber(double value, int precision);

/// The fields of `table` named in `names`, in that order; throws
/// std::logic_error for a name the table lacks (a programming error).
template <typename Record>
FieldTable<Record> SelectFields(const FieldTable<Record>& table, const std::vector<std::string>& names) {
  FieldTable<Record> selected;
  for (const std::string& name : names) {
    bool found = false;
    for (const Field<Record>& field : table) {
      if (field.name == name) {
        selected.push_back(field);
        found = true;
        break;
      }
    }
    if (!found) throw std::logic_error("SelectFields: no field '" + name + "'");
  }
  return selected;
}

/// A record as a JSON object, one member per field.
template <typename Record>
nlohmann::ordered_json ToJsonObject(const Record& record, const FieldTable<Record>& fields) {
  nlohmann::ordered_json object = nlohmann::ordered_json::object();
  for (const Field<Record>& field : fields) object[field.name] = ToJson(field.get(record), field.precision);
  return object;
}

/// The units of `fields` as a JSON object: name -> unit ("" for none).
template <typename Record>
nlohmann::ordered_json DescribeFields(const FieldTable<Record>& fields) {
  nlohmann::ordered_json object = nlohmann::ordered_json::object();
  for (const Field<Record>& field : fields) object[field.name] = field.unit;
  return object;
}

/// Opens `path` for writing; throws InputError "PATH: cannot open for writing".
std::ofstream OpenOutputFile(const std::string& path);
/// Writes `json` to `path` (indented, a newline at the end); throws
/// InputError naming the file when it cannot be written.
void WriteJsonFile(const std::string& path, const nlohmann::ordered_json& json);

/// Writes a header line, then one line per record, each whole and flushed
/// (a reader never sees half a row); throws InputError naming `name` when
/// the stream fails (disk full).
template <typename Record>
class CsvTableWriter {
 public:
  CsvTableWriter(std::ostream* out, FieldTable<Record> fields, std::string name)
      : out_(out), fields_(std::move(fields)), name_(std::move(name)) {
    std::string header;
    for (std::size_t i = 0; i < fields_.size(); ++i) header += (i ? "," : "") + fields_[i].name;
    WriteLine(header);
  }
  void Write(const Record& record) {
    std::string line;
    for (std::size_t i = 0; i < fields_.size(); ++i) {
      if (i) line += ',';
      line += FormatCsvCell(fields_[i].get(record), fields_[i].precision);
    }
    WriteLine(line);
  }
  const FieldTable<Record>& fields() const { return fields_; }

 private:
  void WriteLine(const std::string& line);
  std::ostream* out_;
  FieldTable<Record> fields_;
  std::string name_;
};

namespace internal {
void WriteCsvLine(std::ostream* out, const std::string& line, const std::string& name);
}  // namespace internal

template <typename Record>
void CsvTableWriter<Record>::WriteLine(const std::string& line) {
  internal::WriteCsvLine(out_, line, name_);
}

}  // namespace unveil
