#include "lib/common/field_table.h"

#include <cctype>
#include <charconv>
#include <fstream>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>

#include "lib/common/check.h"

namespace unveil {

std::string FormatNumber(double value, int precision) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  if (precision <= 0) {
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);  // shortest round-trip
    return std::string(buffer, result.ptr);
  }
  std::snprintf(buffer, sizeof(buffer), "%.*g", precision, value);
  return buffer;
}

std::string FormatCsvCell(const FieldValue& value, int precision) {
  struct Visitor {
    int precision;
    std::string operator()(std::monostate) const { return ""; }
    std::string operator()(bool b) const { return b ? "1" : "0"; }
    std::string operator()(long long i) const { return std::to_string(i); }
    std::string operator()(double d) const { return FormatNumber(d, precision); }
    std::string operator()(const std::string& s) const {
      if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
      std::string quoted = "\"";
      for (char c : s) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
      return quoted + "\"";
    }
  };
  return std::visit(Visitor{precision}, value);
}

nlohmann::ordered_json ToJson(const FieldValue& value, int precision) {
  struct Visitor {
    int precision;
    nlohmann::ordered_json operator()(std::monostate) const { return nullptr; }
    nlohmann::ordered_json operator()(bool b) const { return b; }
    nlohmann::ordered_json operator()(long long i) const { return i; }
    nlohmann::ordered_json operator()(double d) const {
      if (!std::isfinite(d)) return FormatNumber(d, 0);
      // nlohmann writes the shortest round-trip text; a set precision rounds first.
      return precision > 0 ? std::strtod(FormatNumber(d, precision).c_str(), nullptr) : d;
    }
    nlohmann::ordered_json operator()(const std::string& s) const { return s; }
  };
  return std::visit(Visitor{precision}, value);
}

std::ofstream OpenOutputFile(const std::string& path) {
  std::ofstream out(path);
  UNVEIL_THROW_UNLESS(out.good(), path << ": cannot open for writing");
  return out;
}

void WriteJsonFile(const std::string& path, const nlohmann::ordered_json& json) {
  std::ofstream out = OpenOutputFile(path);
  out << json.dump(2) << '\n';
  out.flush();
  UNVEIL_THROW_UNLESS(out.good(), path << ": write failed (disk full?)");
}

std::vector<std::string> SplitAtCommas(const std::string& text) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    parts.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return parts;
    start = comma + 1;
  }
}

bool ParseCell(const std::string& cell, bool* value) {
  if (cell != "0" && cell != "1") return false;
  *value = cell == "1";
  return true;
}

bool ParseCell(const std::string& cell, long long* value) {
  const char* end = cell.data() + cell.size();
  const auto [ptr, error] = std::from_chars(cell.data(), end, *value);
  return !cell.empty() && error == std::errc() && ptr == end;
}

bool ParseCell(const std::string& cell, double* value) {
  if (cell.empty() || std::isspace(static_cast<unsigned char>(cell.front()))) return false;
  char* end = nullptr;
  *value = std::strtod(cell.c_str(), &end);  // the shortest round-trip text reads back exactly; inf, -inf, nan
  return end == cell.c_str() + cell.size();
}

namespace internal {

nlohmann::ordered_json& NestedMember(nlohmann::ordered_json* object, const std::string& name) {
  nlohmann::ordered_json* at = object;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t dot = name.find('.', begin);
    const std::string part = name.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin);
    const std::size_t bracket = part.find('[');
    if (bracket == std::string::npos) {
      at = &(*at)[part];
    } else {
      at = &(*at)[part.substr(0, bracket)][std::stoul(part.substr(bracket + 1))];
    }
    if (dot == std::string::npos) return *at;
    begin = dot + 1;
  }
}

void WriteCsvLine(std::ostream* out, const std::string& line, const std::string& name) {
  *out << line << '\n' << std::flush;
  UNVEIL_THROW_UNLESS(out->good(), name << ": writing the CSV failed (disk full?)");
}

std::vector<std::vector<std::string>> ReadCsvCells(const std::string& path) {
  std::ifstream in(path);
  UNVEIL_THROW_UNLESS(in.good(), path << ": cannot open");
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    rows.push_back(SplitAtCommas(line));
  }
  UNVEIL_THROW_UNLESS(!rows.empty() && !rows.front().front().empty(), path << ": no header line");
  return rows;
}

void RequireCsv(bool ok, const std::string& message) { UNVEIL_THROW_UNLESS(ok, message); }

void WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream out = OpenOutputFile(path);
  out << text;
  out.flush();
  UNVEIL_THROW_UNLESS(out.good(), path << ": write failed (disk full?)");
}

}  // namespace internal
}  // namespace unveil
