// Command-line parsing shared by the subcommands: every bad value is one line that names the
// option and the value, thrown as InputError (the value parsers are apps/job/option_values.h).
#pragma once
#include <string>
#include <vector>

#include "apps/job/option_values.h"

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

using terrell::parseDouble;
using terrell::parseInt;
using terrell::parseSeed;
using terrell::parseVelocity;

}  // namespace terrell::cli
