#include "lib/common/field_table.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

namespace unveil {
namespace {

struct Row {
  double x{0.0};
  std::optional<int> count;
  std::string name;
  bool flag{false};
};

FieldTable<Row> Table() {
  return {
      {"x", "m", 0, [](const Row& r) -> FieldValue { return r.x; }},
      {"count", "", 0,
       [](const Row& r) -> FieldValue {
         return r.count ? FieldValue(static_cast<long long>(*r.count)) : FieldValue(kMissing);
       }},
      {"name", "", 0, [](const Row& r) -> FieldValue { return r.name; }},
      {"flag", "", 0, [](const Row& r) -> FieldValue { return r.flag; }},
      {"x3", "m", 3, [](const Row& r) -> FieldValue { return r.x; }},
  };
}

// Every special value is spelled one way, in CSV and in JSON.
TEST(FieldTable, SpellingsAreTheSameEverywhere) {
  const double inf = std::numeric_limits<double>::infinity();
  std::ostringstream csv;
  {
    CsvTableWriter<Row> writer(&csv, Table(), "test.csv");
    writer.Write({0.1, 3, "plain", true});
    writer.Write({inf, std::nullopt, "a,\"b\"", false});
    writer.Write({-inf, 0, "", false});
  }
  EXPECT_EQ(csv.str(),
            "x,count,name,flag,x3\n"
            "0.1,3,plain,1,0.1\n"
            "inf,,\"a,\"\"b\"\"\",0,inf\n"
            "-inf,0,,0,-inf\n");
  const nlohmann::ordered_json json = ToJsonObject(Row{inf, std::nullopt, "n", true}, Table());
  EXPECT_EQ(json.dump(), R"({"x":"inf","count":null,"name":"n","flag":true,"x3":"inf"})");
  EXPECT_EQ(ToJsonObject(Row{1.0 / 3.0, 2, "", false}, Table()).dump(),
            R"({"x":0.3333333333333333,"count":2,"name":"","flag":false,"x3":0.333})");
  EXPECT_EQ(DescribeFields(Table()).dump(), R"({"x":"m","count":"","name":"","flag":"","x3":"m"})");
}

// A configuration's fields nest at each '.' and index arrays with [K], in
// the order of the table, spelled as every table spells its values.
TEST(FieldTable, NestedNamesMakeObjectsAndArrays) {
  const FieldTable<Row> nested = {
      {"a.x", "m", 0, [](const Row& r) -> FieldValue { return r.x; }},
      {"v[1]", "", 0, [](const Row& r) -> FieldValue { return r.name; }},
      {"v[0]", "", 0, [](const Row& r) -> FieldValue { return r.flag; }},
      {"a.b.count", "", 0, [](const Row& r) -> FieldValue { return static_cast<long long>(*r.count); }},
      {"top", "", 0, [](const Row&) -> FieldValue { return -std::numeric_limits<double>::infinity(); }},
  };
  EXPECT_EQ(ToNestedJsonObject(Row{0.5, 7, "n", true}, nested).dump(),
            R"({"a":{"x":0.5,"b":{"count":7}},"v":[true,"n"],"top":"-inf"})");
  // Without a '.' or '[', as ToJsonObject().
  EXPECT_EQ(ToNestedJsonObject(Row{0.1, 3, "plain", true}, Table()).dump(),
            ToJsonObject(Row{0.1, 3, "plain", true}, Table()).dump());
}

// Exact numbers read back to the same double.
TEST(FieldTable, NumbersRoundTrip) {
  for (double v : {0.1, 1.0 / 3.0, 2.0 / 3.0 * 1e-300, 6.02214076e23, -0.0, 5e-324}) {
    EXPECT_EQ(std::strtod(FormatNumber(v, 0).c_str(), nullptr), v) << FormatNumber(v, 0);
  }
  EXPECT_EQ(FormatNumber(std::nan(""), 0), "nan");
  EXPECT_THROW(SelectFields(Table(), {"x", "nothing"}), std::logic_error);
  EXPECT_EQ(SelectFields(Table(), {"name", "x"})[0].name, "name");
}

}  // namespace
}  // namespace unveil
