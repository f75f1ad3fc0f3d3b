#pragma once
#include <string>

namespace terrell::cli {

// A one-line progress bar on a terminal (stderr); silent when stderr is not a tty or quiet.
class ProgressBar {
public:
    ProgressBar(std::string label, bool quiet);
    ~ProgressBar();
    void update(double fraction);
    void finish();
    bool enabled() const { return enabled_; }

private:
    std::string label_;
    bool enabled_;
    bool finished_ = false;
    double start_;
};

}  // namespace terrell::cli
