// Option values read from their text: every bad value is one line that names the option and the
// value, thrown as InputError — for the command line and the Python module alike, which hands
// its arguments over as the text a user would have typed.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "core/vecmath.h"
#include "util/error.h"

namespace terrell {

int parseInt(const std::string& option, const std::string& value, long lo, long hi);
uint64_t parseSeed(const std::string& option, const std::string& value);
double parseDouble(const std::string& option, const std::string& value);
// "EV" in stops, or "auto": none (the preview's automatic exposure, io/exposure.h).
std::optional<double> parseExposure(const std::string& option, const std::string& value);
// "NAME=bx,by,bz" with finite components and |β| < 1.
std::pair<std::string, Vec3> parseVelocity(const std::string& option, const std::string& value);
// "bx,by,bz" with finite components and |β| < 1.
Vec3 parseBeta(const std::string& option, const std::string& value);

}  // namespace terrell
