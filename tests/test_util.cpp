// util/: the CSV reader every table goes through (rows, cells, what is left out, numbers), and
// the one way to run another program (its output, exit status, folder, and the errors of a
// program that cannot be run). Its callers are tested as well: the bench (Bench.JsonSmoke), the
// study's chart (test_study) and the farm (tests/slurm).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "util/child_process.h"
#include "util/csv.h"

namespace terrell {
namespace {

namespace fs = std::filesystem;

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

TEST(ChildProcess, CapturesOutputAndExitStatus) {
    const ChildResult r = runChild({"sh", "-c", "echo out; echo err >&2; exit 3"}, ChildOptions::captured());
    EXPECT_TRUE(r.started) << r.error;
    EXPECT_EQ(r.exitCode, 3);
    EXPECT_EQ(r.output, "out\nerr\n");
    EXPECT_GE(r.seconds, 0.0);
    // Arguments are not shell syntax: a quote, a space and a $ reach the program as they are.
    const ChildResult args = runChild({"/bin/echo", "it's", "a b", "$HOME"}, ChildOptions::captured());
    EXPECT_EQ(args.exitCode, 0);
    EXPECT_EQ(args.output, "it's a b $HOME\n");
}

TEST(ChildProcess, RunsInAFolder) {
    const ChildResult r = runChild({"pwd"}, ChildOptions::captured("/usr"));
    EXPECT_EQ(r.exitCode, 0) << r.error;
    EXPECT_EQ(r.output, "/usr\n");
    const ChildResult missing = runChild({"pwd"}, ChildOptions::captured("/no/such/folder"));
    EXPECT_FALSE(missing.started);
    EXPECT_NE(missing.error.find("/no/such/folder"), std::string::npos) << missing.error;
}

TEST(ChildProcess, SignalsAndProgramsThatCannotRun) {
    const ChildResult killed = runChild({"sh", "-c", "kill -TERM $$"});
    EXPECT_TRUE(killed.started);
    EXPECT_EQ(killed.exitCode, -1);
    EXPECT_EQ(killed.signal, 15);
    // Not on PATH, not there, not executable, and executable but no program (exec fails).
    const std::string dir = ::testing::TempDir(), text = dir + "/terrell_not_a_program",
                      notExec = dir + "/terrell_not_executable";
    for (const std::string& f : {text, notExec}) std::ofstream(f) << "not a program\n";
    fs::permissions(text, fs::perms::owner_all);
    fs::permissions(notExec, fs::perms::owner_read | fs::perms::owner_write);
    for (const std::string& program : {std::string("terrell-no-such-program"), std::string("/no/such/program"),
                                       notExec, text}) {
        const ChildResult r = runChild({program, "x"}, ChildOptions::captured());
        EXPECT_FALSE(r.started) << program;
        EXPECT_EQ(r.exitCode, -1) << program;
        EXPECT_EQ(r.error.rfind("cannot run '" + program + "': ", 0), 0u) << r.error;
    }
    fs::remove(text);
    fs::remove(notExec);
    EXPECT_FALSE(runChild({}).started);
    EXPECT_EQ(findProgram("sh").find('/'), 0u);
    EXPECT_EQ(findProgram("terrell-no-such-program"), "");
}

}  // namespace
}  // namespace terrell
