#include "io/messages.h"

#include <cmath>
#include <cstdio>

#include "io/one_line.h"
#include "util/error.h"

namespace terrell {

std::string fmtNum(double x) {
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    char buf[64];
    if (x == std::floor(x) && std::fabs(x) < 1e15)
        std::snprintf(buf, sizeof buf, "%.0f", x);
    else
        std::snprintf(buf, sizeof buf, "%.9g", x);
    return buf;
}

namespace {

void appendJson(std::string& out, const JsonValue& v, int depth) {
    if (out.size() > 120) return;
    if (v.isNumber()) {
        out += fmtNum(v.asNumber());
    } else if (v.isBool()) {
        out += v.asBool() ? "true" : "false";
    } else if (v.isString()) {
        out += '"';
        for (char c : v.asString()) {
            if (c == '"' || c == '\\') out += '\\';
            out += (static_cast<unsigned char>(c) < 0x20) ? ' ' : c;
        }
        out += '"';
    } else if (v.isArray()) {
        out += '[';
        for (size_t i = 0; i < v.size(); ++i) {
            if (i) out += ',';
            if (depth > 4 || out.size() > 120) { out += "..."; break; }
            appendJson(out, v[i], depth + 1);
        }
        out += ']';
    } else if (v.isObject()) {
        out += '{';
        bool first = true;
        for (const auto& kv : v.asObject()) {
            if (!first) out += ',';
            first = false;
            if (depth > 4 || out.size() > 120) { out += "..."; break; }
            out += '"' + kv.first + "\":";
            appendJson(out, kv.second, depth + 1);
        }
        out += '}';
    } else {
        out += "null";
    }
}

}  // namespace

std::string toJson(const JsonValue& v) {
    std::string s;
    appendJson(s, v, 0);
    if (s.size() > 120) s = s.substr(0, 117) + "...";
    return s;
}

std::string vecJson(const Vec3& v) {
    return "[" + fmtNum(v.x) + "," + fmtNum(v.y) + "," + fmtNum(v.z) + "]";
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

std::string indexed(const char* array, size_t i, const std::string& name) {
    std::string s = std::string(array) + "[" + std::to_string(i) + "]";
    if (!name.empty()) s += "(" + name + ")";
    return s;
}

// Names and keys come from the file as written, and JSON allows a line break in either: the
// message is made one line here, where every message of a scene file is made.
void Diagnostics::fail(const std::string& where, const std::string& what) const {
    throw InputError(oneLine(file_ + ": " + where + ": " + what));
}

void Diagnostics::warn(const std::string& where, const std::string& what) const {
    warnings_->push_back(oneLine(file_ + ": " + where + ": " + what));
}

}  // namespace terrell
