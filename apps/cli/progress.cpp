#include "apps/cli/progress.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "util/error.h"

namespace terrell::cli {

namespace {
double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

ProgressStyle parseProgressStyle(const std::string& option, const std::string& value, bool stderrIsTty) {
    if (value == "auto") return stderrIsTty ? ProgressStyle::Bar : ProgressStyle::None;
    if (value == "bar") return ProgressStyle::Bar;
    if (value == "log") return ProgressStyle::Log;
    if (value == "none") return ProgressStyle::None;
    throw InputError(option + ": '" + value + "': unknown progress style (auto, bar, log, none)");
}

ProgressBar::ProgressBar(std::string label, ProgressStyle style)
    : label_(std::move(label)), style_(style), start_(now()) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(double f) {
    if (style_ == ProgressStyle::None || finished_) return;
    double elapsed = now() - start_;
    // f is the share of samples done, so the time left is the samples left at the rate so far.
    char left[32] = "";
    if (f > 0.005 && f < 1) std::snprintf(left, sizeof left, ", ~%.1f s left", elapsed * (1 - f) / f);
    if (style_ == ProgressStyle::Log) {
        int percent = int(std::floor(100 * f));
        if (percent <= lastPercent_ || (percent < 100 && elapsed - lastLog_ < 1.0)) return;
        lastPercent_ = percent;
        lastLog_ = elapsed;
        std::fprintf(stderr, "terrell: %s %5.1f%%, %.1f s elapsed%s\n", label_.c_str(), 100 * f, elapsed, left);
        std::fflush(stderr);
        return;
    }
    const int width = 40;
    int filled = int(f * width + 0.5);
    std::fprintf(stderr, "\r%s [%-*s] %5.1f%%  %6.1f s elapsed%s \033[K", label_.c_str(), width,
                 std::string(filled, '#').c_str(), 100 * f, elapsed, left);
    std::fflush(stderr);
}

void ProgressBar::finish() {
    if (style_ != ProgressStyle::Bar || finished_) return;
    finished_ = true;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
}

}  // namespace terrell::cli
