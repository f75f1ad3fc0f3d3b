// Command-line parsing shared by the subcommands: every bad value is one line that names the
// option and the value, thrown as InputError.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/vecmath.h"

namespace terrell::cli {

class Args {
public:
    Args(std::vector<std::string> args) : args_(std::move(args)) {}
    bool done() const { return i_ >= args_.size(); }
    const std::string& peek() const { return args_[i_]; }
    std::string next() { return args_[i_++]; }
    // The value following option `name` (error when missing).
    std::string value(const std::string& name);

private:
    std::vector<std::string> args_;
    size_t i_ = 0;
};

int parseInt(const std::string& option, const std::string& value, long lo, long hi);
uint64_t parseSeed(const std::string& option, const std::string& value);
double parseDouble(const std::string& option, const std::string& value);
// "NAME=bx,by,bz" with finite components and |β| < 1.
std::pair<std::string, Vec3> parseVelocity(const std::string& option, const std::string& value);

}  // namespace terrell::cli
