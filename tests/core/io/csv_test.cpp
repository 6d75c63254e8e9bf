#include "blendmetric/io/csv.h"

#include <gtest/gtest.h>

#include "blendmetric/io/input_error.h"

namespace blendmetric {
namespace {

TEST(Csv, ParsesQuotesCrLfAndBom) {
  const CsvTable t =
      parse_csv("\xEF\xBB\xBFid,name\r\n1,\"a, \"\"b\"\"\"\r\n\r\n2,plain\n", "t.csv");
  ASSERT_EQ(t.header, (std::vector<std::string>{"id", "name"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0][1], "a, \"b\"");
  EXPECT_EQ(t.row_lines[1], 4);
  EXPECT_EQ(t.integer(1, 0), 2);
}

TEST(Csv, ErrorsNameFileLineAndColumn) {
  auto msg = [](const std::string& text) {
    try {
      const CsvTable t = parse_csv(text, "t.csv");
      t.number(0, 1);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(msg("a,b\n1,2,3\n"), "t.csv:2: expected 2 cells, found 3");
  EXPECT_EQ(msg("a,b\n1,nan\n"), "t.csv:2: column 'b': 'nan' is not a finite number");
  EXPECT_EQ(msg("a,b\n1,\"x\n"), "t.csv:3: unterminated quoted cell");
  EXPECT_EQ(msg(""), "t.csv: empty file (no header row)");
  EXPECT_EQ(msg("a,b\n1,x\"y\n"), "t.csv:2: stray quote in cell");
}

TEST(Csv, FiniteDoubleParsing) {
  double v = 0;
  EXPECT_TRUE(parse_finite_double(" +1.5e2 ", v));
  EXPECT_DOUBLE_EQ(v, 150.0);
  EXPECT_FALSE(parse_finite_double("1e999", v));
  EXPECT_FALSE(parse_finite_double("inf", v));
  EXPECT_FALSE(parse_finite_double("", v));
  EXPECT_FALSE(parse_finite_double("1.0x", v));
  EXPECT_EQ(csv_escape("a,b"), "\"a,b\"");
}

}  // namespace
}  // namespace blendmetric
