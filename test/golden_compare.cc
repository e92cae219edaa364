// golden_compare GOLDEN NEW [--key COLUMN]: compares an output with its golden.
//
// CSV (.csv): every golden column must be in NEW (NEW may have more columns,
// in any order) and every golden row must have its row in NEW: the same row
// number, or with --key the row whose COLUMN has the same value (the golden
// then holds a subset of the rows). JSON (.json): every golden leaf must be at
// the same path in NEW (NEW may have more members). Numbers are equal when
// they are the same double or differ by at most 1e-12 x max(1, |golden|)
// (floating-point order may legitimately change in a restructuring; nothing
// else may); strings must be identical. Fields that measure the machine, not
// the run (wall_time_s, threads, the controller's compute times), are not
// compared.
//
// Renamed columns (kRenamed) are looked for under their new names.
//
// Spellings: an infinite number is "inf" in every table the one writer
// writes; before it, the study's scenes.csv wrote it "null" and JSON files
// wrote it null: those read as +inf here. (Missing is an empty CSV cell.)
//
// Prints one line per difference (at most 20) and a summary; exit 0 when
// equal, 1 when not, 2 on a bad file.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

constexpr double kTolerance = 1e-12;
const std::set<std::string> kNotCompared = {"wall_time_s",          "threads",
                                            "controller_time_s",    "frame_time_s",
                                            "compute_step_mean_ms", "compute_frame_mean_ms",
                                            "compute_frame_max_ms"};
// Columns renamed by the one record (one name per field everywhere): the
// study's trajectories called the cloud sizes n and m, run.csv n_ooi and
// n_obstacle.
const std::map<std::string, std::string> kRenamed = {{"n", "n_ooi"}, {"m", "n_obstacle"}};

struct Report {
  long long compared{0}, differing{0};
  double max_difference{0.0};
  void Differ(const std::string& where, const std::string& golden, const std::string& now) {
    if (++differing <= 20) {
      std::printf("  %s: golden %s, now %s\n", where.c_str(), golden.c_str(), now.c_str());
    }
  }
};

std::optional<double> ParseNumber(const std::string& text) {
  if (text == "inf" || text == "null") return std::numeric_limits<double>::infinity();
  if (text == "-inf") return -std::numeric_limits<double>::infinity();
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  return value;
}

// Compares two cells; numbers numerically, anything else as text.
void CompareValue(const std::string& where, const std::string& golden, const std::string& now,
                  Report* report) {
  ++report->compared;
  const auto a = ParseNumber(golden), b = ParseNumber(now);
  if (a && b) {
    if (*a == *b || (std::isnan(*a) && std::isnan(*b))) return;
    const double difference = std::abs(*a - *b);
    if (std::isfinite(difference)) report->max_difference = std::max(report->max_difference, difference);
    if (difference <= kTolerance * std::max(1.0, std::abs(*a))) return;
  } else if (golden == now) {
    return;
  }
  report->Differ(where, golden.empty() ? "(empty)" : golden, now.empty() ? "(empty)" : now);
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int Column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  }
};

Table ReadCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "golden_compare: %s: cannot open\n", path.c_str());
    std::exit(2);
  }
  Table table;
  std::string line;
  if (!std::getline(in, line)) {
    std::fprintf(stderr, "golden_compare: %s: empty\n", path.c_str());
    std::exit(2);
  }
  table.header = SplitCsvLine(line);
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    table.rows.push_back(SplitCsvLine(line));
    if (table.rows.back().size() != table.header.size()) {
      std::fprintf(stderr, "golden_compare: %s:%d: %zu cells for %zu columns\n", path.c_str(), number,
                   table.rows.back().size(), table.header.size());
      std::exit(2);
    }
  }
  return table;
}

void CompareCsv(const std::string& golden_path, const std::string& new_path, const std::string& key,
                Report* report) {
  const Table golden = ReadCsv(golden_path), now = ReadCsv(new_path);
  std::vector<int> column(golden.header.size());
  for (std::size_t c = 0; c < golden.header.size(); ++c) {
    column[c] = now.Column(golden.header[c]);
    const auto renamed = kRenamed.find(golden.header[c]);
    if (column[c] < 0 && renamed != kRenamed.end()) column[c] = now.Column(renamed->second);
    if (column[c] < 0) report->Differ("column " + golden.header[c], "present", "missing");
  }
  const int key_golden = key.empty() ? -1 : golden.Column(key);
  const int key_now = key.empty() ? -1 : now.Column(key);
  if (!key.empty() && (key_golden < 0 || key_now < 0)) {
    std::fprintf(stderr, "golden_compare: key column '%s' missing\n", key.c_str());
    std::exit(2);
  }
  if (key.empty() && golden.rows.size() != now.rows.size()) {
    report->Differ("rows", std::to_string(golden.rows.size()), std::to_string(now.rows.size()));
  }
  std::size_t next = 0;  // with a key: rows are in key order in both
  for (std::size_t r = 0; r < golden.rows.size(); ++r) {
    const std::vector<std::string>* match = nullptr;
    if (key.empty()) {
      if (r < now.rows.size()) match = &now.rows[r];
    } else {
      const auto want = ParseNumber(golden.rows[r][key_golden]);
      for (; next < now.rows.size(); ++next) {
        const auto have = ParseNumber(now.rows[next][key_now]);
        if (want && have && std::abs(*want - *have) <= kTolerance * std::max(1.0, std::abs(*want))) {
          match = &now.rows[next];
          break;
        }
      }
    }
    const std::string where = "row " + std::to_string(r + 2) +
                              (key.empty() ? "" : " (" + key + " " + golden.rows[r][key_golden] + ")");
    if (!match) {
      report->Differ(where, "present", "missing");
      continue;
    }
    for (std::size_t c = 0; c < golden.header.size(); ++c) {
      if (column[c] < 0 || kNotCompared.count(golden.header[c])) continue;
      CompareValue(where + " " + golden.header[c], golden.rows[r][c], (*match)[column[c]], report);
    }
  }
}

std::string LeafText(const nlohmann::json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_number_float()) {
    char buffer[64];
    std::snprintf(buffer, sizeof(buffer), "%.17g", value.get<double>());
    return buffer;
  }
  return value.dump();  // integers, booleans, null
}

void CompareJson(const std::string& path, const nlohmann::json& golden, const nlohmann::json* now,
                 Report* report) {
  if (golden.is_object() || golden.is_array()) {
    for (auto it = golden.begin(); it != golden.end(); ++it) {
      const std::string key = golden.is_object() ? it.key() : std::to_string(it - golden.begin());
      if (golden.is_object() && kNotCompared.count(key)) continue;
      const std::string child = path.empty() ? key : path + "." + key;
      const nlohmann::json* found = nullptr;
      if (now && golden.is_object() && now->is_object() && now->contains(key)) found = &(*now)[key];
      if (now && golden.is_array() && now->is_array()) {
        const auto index = static_cast<std::size_t>(it - golden.begin());
        if (index < now->size()) found = &(*now)[index];
      }
      CompareJson(child, *it, found, report);
    }
    return;
  }
  if (!now) {
    ++report->compared;
    report->Differ(path, LeafText(golden), "missing");
    return;
  }
  CompareValue(path, LeafText(golden), LeafText(*now), report);
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "golden_compare: %s: cannot open\n", path.c_str());
    std::exit(2);
  }
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "golden_compare: %s: %s\n", path.c_str(), e.what());
    std::exit(2);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 && !(argc == 5 && std::string(argv[3]) == "--key")) {
    std::fprintf(stderr, "usage: golden_compare GOLDEN NEW [--key COLUMN]\n");
    return 2;
  }
  const std::string golden = argv[1], now = argv[2];
  Report report;
  const bool json = golden.size() > 5 && golden.substr(golden.size() - 5) == ".json";
  std::printf("%s\n", golden.c_str());
  if (json) {
    const nlohmann::json a = ReadJson(golden), b = ReadJson(now);
    CompareJson("", a, &b, &report);
  } else {
    CompareCsv(golden, now, argc == 5 ? argv[4] : "", &report);
  }
  std::printf("  %lld values compared, %lld differing, largest difference %.3g: %s\n", report.compared,
              report.differing, report.max_difference, report.differing == 0 ? "equal" : "DIFFERENT");
  return report.differing == 0 ? 0 : 1;
}
