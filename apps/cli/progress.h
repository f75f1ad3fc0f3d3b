#pragma once
#include <string>

namespace terrell::cli {

// How a render reports progress on stderr: a one-line bar redrawn in place (a terminal), one
// plain line per percent at most once a second (logs: Slurm's per-task files, the Blender
// add-on, which parses them), or nothing.
enum class ProgressStyle { Bar, Log, None };

// `auto` is a bar on a terminal and nothing otherwise.
ProgressStyle parseProgressStyle(const std::string& option, const std::string& value, bool stderrIsTty);

class ProgressBar {
public:
    ProgressBar(std::string label, ProgressStyle style);
    ~ProgressBar();
    // fraction: the share of samples done.
    void update(double fraction);
    void finish();

private:
    std::string label_;
    ProgressStyle style_;
    bool finished_ = false;
    double start_, lastLog_ = -1;
    int lastPercent_ = -1;
};

}  // namespace terrell::cli
