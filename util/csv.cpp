#include "util/csv.h"

#include <cstdlib>

namespace terrell::csv {

namespace {

// s[begin, end) without its leading and trailing blanks, into `out`.
void trimmed(const std::string& s, size_t begin, size_t end, std::string& out) {
    const char* const blanks = " \t\r";
    const size_t a = s.find_first_not_of(blanks, begin);
    if (a == std::string::npos || a >= end) {
        out.clear();
        return;
    }
    out.assign(s, a, s.find_last_not_of(blanks, end - 1) - a + 1);
}

}  // namespace

bool Reader::next(Row& row) {
    while (std::getline(in_, raw_)) {
        ++line_;
        trimmed(raw_, 0, raw_.size(), row.text);
        if (row.text.empty() || row.text[0] == '#') continue;
        row.line = line_;
        size_t n = 0;
        for (size_t begin = 0;; ++n) {
            const size_t comma = row.text.find(',', begin);
            const size_t end = comma == std::string::npos ? row.text.size() : comma;
            if (row.cells.size() <= n) row.cells.emplace_back();
            trimmed(row.text, begin, end, row.cells[n]);
            if (comma == std::string::npos) break;
            begin = comma + 1;
        }
        row.cells.resize(n + 1);
        return true;
    }
    return false;
}

bool number(const std::string& cell, double& out) {
    if (cell.empty()) return false;
    char* end = nullptr;
    out = std::strtod(cell.c_str(), &end);
    return end == cell.c_str() + cell.size();
}

}  // namespace terrell::csv
