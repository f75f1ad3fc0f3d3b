// The one CSV reader: the CIE tables (spectral/cie.cpp), spectrum files (Spectrum::fromCsv)
// and star lists (io/star_list.cpp) are all read through it. A row is a line, its cells split
// at commas; there is no quoting (no cell of these files holds a comma). What a row must hold,
// and the error that names the file when it does not, stays with each reader.
#pragma once
#include <istream>
#include <string>
#include <vector>

namespace terrell::csv {

struct Row {
    long line = 0;                   // 1-based line number in the text
    std::string text;                // the line without its surrounding blanks
    std::vector<std::string> cells;  // split at every ',' and trimmed: "a,,b" has 3, "a," has 2
};

// The rows of a stream, one at a time (a star list may have a million): lines (ending in '\n')
// trimmed of spaces, tabs and '\r' (so a CRLF file reads as LF), blank lines and lines that
// start with '#' left out. The caller checks the stream's bad() for a read error at the end.
class Reader {
public:
    explicit Reader(std::istream& in) : in_(in) {}
    // The next row into `row` (its storage reused); false at the end of the stream.
    bool next(Row& row);

private:
    std::istream& in_;
    std::string raw_;
    long line_ = 0;
};

// A trimmed cell as a number: true when strtod reads the whole of it (so "inf" and "nan" are
// numbers: check std::isfinite when they are not wanted; a value too large reads as inf).
bool number(const std::string& cell, double& out);

}  // namespace terrell::csv
