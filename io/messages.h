// Scene-file messages (docs/scene-format.md 1): every error and warning is one line
// "FILE: WHERE: WHAT", WHERE a JSON path that names array entries with their names
// (materials[2](Paint).extras.terrell.bsdf) and WHAT usually "value: reason", the value shown
// as compact JSON. The loader and the extras parser share this file, so a message reads the
// same whichever of them finds the problem.
#pragma once
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "core/vecmath.h"
#include "io/json_value.h"

namespace terrell {

// A number as a message shows it: integers without a decimal point, others with 9 significant
// digits, "nan", "inf", "-inf".
std::string fmtNum(double x);
// A value as compact JSON on one line, cut at about 120 characters and below depth 4 ("...").
std::string toJson(const JsonValue& v);
std::string vecJson(const Vec3& v);        // [x,y,z]
std::string quoted(const std::string& s);  // "s", as is
// "array[i]", or "array[i](name)" when the entry has a name.
std::string indexed(const char* array, size_t i, const std::string& name);

// Where the messages about one file go: fail() throws the InputError, warn() appends to
// `warnings` (not null; SceneDesc::warnings for the loader).
class Diagnostics {
public:
    Diagnostics(std::string file, std::vector<std::string>* warnings)
        : file_(std::move(file)), warnings_(warnings) {}

    const std::string& file() const { return file_; }
    [[noreturn]] void fail(const std::string& where, const std::string& what) const;
    void warn(const std::string& where, const std::string& what) const;

private:
    std::string file_;
    std::vector<std::string>* warnings_;
};

}  // namespace terrell
