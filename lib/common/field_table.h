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
#include <limits>
#include <optional>
#include <type_traits>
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
  /// Reads a CSV cell back into the record (ReadCsvTable()); false if the
  /// cell does not spell a value of the field. Empty for write-only fields.
  std::function<bool(const std::string& cell, Record*)> set{};
};

/// `text` cut at every comma ("a,,b" gives "a", "", "b"; "" gives one "").
std::vector<std::string> SplitAtCommas(const std::string& text);

/// Reads a cell as the tables spell it: a flag 1/0, an integer, a number
/// (inf, -inf, nan included); false for anything else.
bool ParseCell(const std::string& cell, bool* value);
bool ParseCell(const std::string& cell, long long* value);
bool ParseCell(const std::string& cell, double* value);

namespace internal {
template <typename T>
struct IsOptional : std::false_type {};
template <typename T>
struct IsOptional<std::optional<T>> : std::true_type {};
}  // namespace internal

/// A field bound to a member of the record (bool, an integer type, double,
/// or a std::optional of one, whose nullopt is missing), written and read
/// back through it.
template <typename Record, typename T>
Field<Record> MemberField(std::string name, std::string unit, T Record::*member) {
  Field<Record> field;
  field.name = std::move(name);
  field.unit = std::move(unit);
  if constexpr (internal::IsOptional<T>::value) {
    // The value's own field, on a record holding just it.
    using Value = typename T::value_type;
    struct Holder {
      Value value{};
    };
    const Field<Holder> inner = MemberField<Holder, Value>("", "", &Holder::value);
    field.get = [member, get = inner.get](const Record& r) -> FieldValue {
      return (r.*member) ? get(Holder{*(r.*member)}) : FieldValue(kMissing);
    };
    field.set = [member, set = inner.set](const std::string& cell, Record* r) {
      if (cell.empty()) {
        r->*member = std::nullopt;
        return true;
      }
      Holder holder;
      if (!set(cell, &holder)) return false;
      r->*member = holder.value;
      return true;
    };
  } else {
    field.get = [member](const Record& r) -> FieldValue {
      if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, double>) {
        return r.*member;
      } else {
        return static_cast<long long>(r.*member);
      }
    };
    field.set = [member](const std::string& cell, Record* r) {
      if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, double>) {
        return ParseCell(cell, &(r->*member));
      } else {
        long long v = 0;
        if (!ParseCell(cell, &v) || v < static_cast<long long>(std::numeric_limits<T>::min()) ||
            static_cast<unsigned long long>(v) > static_cast<unsigned long long>(std::numeric_limits<T>::max())) {
          return false;
        }
        r->*member = static_cast<T>(v);
        return true;
      }
    };
  }
  return field;
}

template <typename Record>
using FieldTable = std::vector<Field<Record>>;

/// The fields of a part held as std::optional by a larger record: each
/// missing while the part is absent; reading a cell makes the part.
template <typename Record, typename Part>
FieldTable<Record> OptionalPartFields(const FieldTable<Part>& part_fields, std::optional<Part> Record::*member) {
  FieldTable<Record> table;
  for (const Field<Part>& f : part_fields) {
    Field<Record> field;
    field.name = f.name;
    field.unit = f.unit;
    field.precision = f.precision;
    field.get = [member, get = f.get](const Record& r) -> FieldValue {
      return (r.*member) ? get(*(r.*member)) : FieldValue(kMissing);
    };
    if (f.set) {
      field.set = [member, set = f.set](const std::string& cell, Record* r) {
        if (cell.empty()) return true;  // the part stays as it is (absent, or made by another cell)
        if (!(r->*member)) (r->*member).emplace();
        return set(cell, &*(r->*member));
      };
    }
    table.push_back(std::move(field));
  }
  return table;
}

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

namespace internal {
/// The member of `object` that `name` spells: nested at each '.', an array
/// element for a part "NAME[K]" ("depth_cleaning.edge_ratio",
/// "roi_center_W[2]"); created (null) where it is absent.
nlohmann::ordered_json& NestedMember(nlohmann::ordered_json* object, const std::string& name);
}  // namespace internal

/// A configuration as a JSON object (the "parameters" of run.json and
/// summary.json, the servo's parameters message): as ToJsonObject(), each
/// field's name a path through nested objects and arrays
/// (internal::NestedMember()).
template <typename Record>
nlohmann::ordered_json ToNestedJsonObject(const Record& record, const FieldTable<Record>& fields) {
  nlohmann::ordered_json object = nlohmann::ordered_json::object();
  for (const Field<Record>& field : fields) {
    internal::NestedMember(&object, field.name) = ToJson(field.get(record), field.precision);
  }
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
/// The lines of a CSV file split at commas, the header first; throws
/// InputError for a file that cannot be read or has no header.
std::vector<std::vector<std::string>> ReadCsvCells(const std::string& path);
/// Throws InputError(message) unless `ok`.
void RequireCsv(bool ok, const std::string& message);
/// Writes `text` to `path`; throws InputError naming it when it cannot.
void WriteTextFile(const std::string& path, const std::string& text);
}  // namespace internal

template <typename Record>
void CsvTableWriter<Record>::WriteLine(const std::string& line) {
  internal::WriteCsvLine(out_, line, name_);
}

/// Writes `records` to `path` as a Markdown table, one column per field
/// ("name (unit)"), each cell spelled as in CSV ("|" escaped); throws
/// InputError naming the file when it cannot be written.
template <typename Record>
void WriteMarkdownTable(const std::string& path, const std::vector<Record>& records, const FieldTable<Record>& fields) {
  std::string text = "|";
  std::string rule = "|";
  for (const Field<Record>& field : fields) {
    text += " " + field.name + (field.unit.empty() ? "" : " (" + field.unit + ")") + " |";
    rule += " --- |";
  }
  text += "\n" + rule + "\n";
  for (const Record& record : records) {
    text += "|";
    for (const Field<Record>& field : fields) {
      std::string cell = FormatCsvCell(field.get(record), field.precision);
      for (std::size_t at = cell.find('|'); at != std::string::npos; at = cell.find('|', at + 2)) cell.replace(at, 1, "\\|");
      text += " " + cell + " |";
    }
    text += "\n";
  }
  internal::WriteTextFile(path, text);
}

/// Reads a CSV file written by CsvTableWriter with the settable fields of
/// `table`: every one of them must be a column (others are ignored). Cells
/// are not quoted (the tables read back hold no text). Throws InputError
/// "PATH:LINE: COLUMN: cannot read 'CELL'" (or naming the missing column,
/// or a row's wrong number of cells).
template <typename Record>
std::vector<Record> ReadCsvTable(const std::string& path, const FieldTable<Record>& table) {
  const std::vector<std::vector<std::string>> rows = internal::ReadCsvCells(path);
  const std::vector<std::string>& header = rows.front();
  std::vector<std::pair<std::size_t, const Field<Record>*>> columns;
  for (const Field<Record>& field : table) {
    if (!field.set) continue;
    std::size_t c = 0;
    while (c < header.size() && header[c] != field.name) ++c;
    internal::RequireCsv(c < header.size(), path + ": no column '" + field.name + "'");
    columns.emplace_back(c, &field);
  }
  std::vector<Record> records;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::string where = path + ":" + std::to_string(r + 1) + ": ";
    internal::RequireCsv(rows[r].size() == header.size(), where + std::to_string(rows[r].size()) + " cells, the header has " +
                                                             std::to_string(header.size()));
    Record record{};
    for (const auto& [c, field] : columns) {
      internal::RequireCsv(field->set(rows[r][c], &record), where + field->name + ": cannot read '" + rows[r][c] + "'");
    }
    records.push_back(record);
  }
  return records;
}

}  // namespace unveil
