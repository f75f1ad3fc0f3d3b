// Library messages (OpenEXR, OpenColorIO, tinygltf) may span lines; InputError messages are one
// line.
#pragma once
#include <sstream>
#include <string>

namespace terrell {

// Line breaks become spaces, trailing spaces are dropped: for one message wrapped over lines.
inline std::string oneLine(std::string s) {
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ' ';
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
}

// Each line trimmed, blank lines dropped, the rest joined with "; ": for text that holds one
// message per line, as tinygltf's errors do.
inline std::string joinLines(const std::string& text) {
    std::string out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        size_t a = line.find_first_not_of(" \t\r");
        if (a == std::string::npos) continue;
        size_t b = line.find_last_not_of(" \t\r");
        if (!out.empty()) out += "; ";
        out += line.substr(a, b - a + 1);
    }
    return out;
}

}  // namespace terrell
