#include <catch2/catch.hpp>

#include <sstream>

#include "motioncue/config/csv_table.hpp"

using namespace motioncue;

namespace {
CsvTable parse(const std::string& s) {
  std::istringstream in(s);
  return CsvTable::read(in, "test.csv");
}
}  // namespace

TEST_CASE("csv: columns in any order, extra columns ignored, comments skipped", "[csv]") {
  const auto t = parse("# a comment\nb, a ,extra\n1,2,x\n\n3,4e-1,y\n");
  REQUIRE(t.rows() == 2);
  CHECK(t.number(0, t.require("a")) == 2.0);
  CHECK(t.number(1, t.require("a")) == 0.4);
  CHECK(t.number(1, t.require("b")) == 3.0);
  CHECK(t.line_of(1) == 5);
  CHECK(t.find("nope") == -1);
}

TEST_CASE("csv: bad input names row, line and column", "[csv]") {
  CHECK_THROWS_WITH(parse(""), Catch::Contains("empty input"));
  CHECK_THROWS_WITH(parse("a,a\n1,2\n"), Catch::Contains("twice"));
  CHECK_THROWS_WITH(parse("a,b\n1\n"), Catch::Contains("test.csv:2") && Catch::Contains("1 cells"));
  const auto t = parse("a,b\n1,2\n1,abc\n1,nan\n1,\n");
  CHECK_THROWS_WITH(t.number(1, 1), Catch::Contains("test.csv:3") && Catch::Contains("b") &&
                                        Catch::Contains("row 2") && Catch::Contains("'abc'"));
  CHECK_THROWS_WITH(t.number(2, 1), Catch::Contains("not finite"));
  CHECK_THROWS_WITH(t.number(3, 1), Catch::Contains("empty"));
  CHECK_THROWS_WITH(t.require("c"), Catch::Contains("missing column") && Catch::Contains("a, b"));
}
