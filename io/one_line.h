// Library messages (OpenEXR, OpenColorIO) may span lines; InputError messages are one line.
#pragma once
#include <string>

namespace terrell {

inline std::string oneLine(std::string s) {
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ' ';
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
}

}  // namespace terrell
