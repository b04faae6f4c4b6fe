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

// Excel's "CSV UTF-8" starts with a byte-order mark: the first column keeps its plain name.
TEST_CASE("csv: a UTF-8 byte-order mark before the header is skipped", "[csv]") {
  const auto t = parse("\xEF\xBB\xBFtime_s,ax_mps2\n0,1.5\n0.001,2.5\n");
  REQUIRE(t.header().size() == 2);
  CHECK(t.header()[0] == "time_s");  // not "\xEF\xBB\xBFtime_s"
  CHECK(t.numbers("time_s") == std::vector<double>{0.0, 0.001});
  CHECK(t.numbers("ax_mps2") == std::vector<double>{1.5, 2.5});
  // The mark only counts at the very start; elsewhere it stays part of a name.
  const auto u = parse("time_s,\xEF\xBB\xBF" "b\n0,1\n");
  CHECK(u.find("b") == -1);
  CHECK_THROWS_WITH(parse("\xFF\xFEt\0i\n"), Catch::Contains("UTF-16") && Catch::Contains("test.csv:1"));
}

// Windows line ends: the '\r' is not part of the last cell (a number parses, a name matches)
// and blank CRLF lines are blank.
TEST_CASE("csv: CRLF line ends read like LF", "[csv]") {
  const auto crlf = parse("time_s,ax_mps2\r\n0,1.5\r\n\r\n0.001,-2\r\n");
  const auto lf = parse("time_s,ax_mps2\n0,1.5\n\n0.001,-2\n");
  REQUIRE(crlf.rows() == 2);
  CHECK(crlf.header() == lf.header());
  CHECK(crlf.header()[1] == "ax_mps2");
  for (const char* c : {"time_s", "ax_mps2"}) CHECK(crlf.numbers(c) == lf.numbers(c));
  CHECK(crlf.line_of(1) == 4);
  // A quoted last cell on a CRLF line too.
  const auto q = parse("\"a\",\"b\"\r\n1,\"2\"\r\n");
  CHECK(q.numbers("b") == std::vector<double>{2.0});
}

// RFC 4180 quoting within a line: quoted names and cells, commas and doubled quotes inside.
TEST_CASE("csv: quoted header names and cells", "[csv]") {
  const auto t = parse("\"time_s\", \"ax_mps2\" ,\"note, with comma\",\"say \"\"hi\"\"\"\n\"0\",1.5,\"a,b\",\"x\"\"y\"\n");
  REQUIRE(t.header().size() == 4);
  CHECK(t.header()[0] == "time_s");
  CHECK(t.header()[1] == "ax_mps2");
  CHECK(t.header()[2] == "note, with comma");
  CHECK(t.header()[3] == "say \"hi\"");
  REQUIRE(t.rows() == 1);
  CHECK(t.number(0, t.require("time_s")) == 0.0);
  CHECK(t.number(0, t.require("ax_mps2")) == 1.5);
  CHECK(t.cell(0, 2) == "a,b");
  CHECK(t.cell(0, 3) == "x\"y");
  // A quoted empty cell is empty (and so not a number).
  const auto e = parse("a,b\n1,\"\"\n");
  CHECK_THROWS_WITH(e.number(0, 1), Catch::Contains("empty"));
  // Unclosed quotes and text after a closing quote name the line and column.
  CHECK_THROWS_WITH(parse("a,b\n1,\"2\n"), Catch::Contains("test.csv:2") && Catch::Contains("column 2") &&
                                            Catch::Contains("not closed"));
  CHECK_THROWS_WITH(parse("\"a\"x,b\n1,2\n"), Catch::Contains("test.csv:1") && Catch::Contains("after the closing quote"));
}
