// util/: the CSV reader every table goes through (rows, cells, what is left out, numbers).
// util/child_process is tested through the programs that use it (test_cli's bench, the study's
// chart, tests/slurm).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "util/csv.h"

namespace terrell {
namespace {

std::vector<csv::Row> allRows(const std::string& text) {
    std::istringstream in(text);
    csv::Reader reader(in);
    std::vector<csv::Row> rows;
    for (csv::Row row; reader.next(row);) rows.push_back(row);
    return rows;
}

TEST(Csv, RowsCellsAndLineNumbers) {
    const auto rows = allRows("nm, value \r\n\n# a comment\n  \t\n 400 ,0.5\r\n a,,b\nlast,");
    ASSERT_EQ(rows.size(), 4u);
    EXPECT_EQ(rows[0].line, 1);
    EXPECT_EQ(rows[0].text, "nm, value");
    EXPECT_EQ(rows[0].cells, (std::vector<std::string>{"nm", "value"}));
    EXPECT_EQ(rows[1].line, 5);
    EXPECT_EQ(rows[1].text, "400 ,0.5");
    EXPECT_EQ(rows[1].cells, (std::vector<std::string>{"400", "0.5"}));
    EXPECT_EQ(rows[2].line, 6);
    EXPECT_EQ(rows[2].cells, (std::vector<std::string>{"a", "", "b"}));
    EXPECT_EQ(rows[3].line, 7);  // no final newline
    EXPECT_EQ(rows[3].cells, (std::vector<std::string>{"last", ""}));
    EXPECT_TRUE(allRows("").empty());
    EXPECT_TRUE(allRows("\n#only\n").empty());
}

TEST(Csv, ARowReusedShrinksItsCells) {
    std::istringstream in("1,2,3\n4\n");
    csv::Reader reader(in);
    csv::Row row;
    ASSERT_TRUE(reader.next(row));
    EXPECT_EQ(row.cells.size(), 3u);
    ASSERT_TRUE(reader.next(row));
    EXPECT_EQ(row.cells, (std::vector<std::string>{"4"}));
    EXPECT_FALSE(reader.next(row));
}

TEST(Csv, Numbers) {
    double x = 0;
    EXPECT_TRUE(csv::number("0.25", x));
    EXPECT_EQ(x, 0.25);
    EXPECT_TRUE(csv::number("-1e3", x));
    EXPECT_EQ(x, -1000);
    EXPECT_TRUE(csv::number("inf", x));
    EXPECT_TRUE(std::isinf(x));
    EXPECT_TRUE(csv::number("1e999", x));  // too large: inf, for the caller's finite check
    EXPECT_TRUE(std::isinf(x));
    EXPECT_TRUE(csv::number("nan", x));
    EXPECT_TRUE(std::isnan(x));
    for (const char* bad : {"", "abc", "1.5x", "1 2", "--1"}) EXPECT_FALSE(csv::number(bad, x)) << bad;
}

}  // namespace
}  // namespace terrell
