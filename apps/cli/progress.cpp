#include "apps/cli/progress.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>

namespace terrell::cli {

namespace {
double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

ProgressBar::ProgressBar(std::string label, bool quiet)
    : label_(std::move(label)), enabled_(!quiet && isatty(STDERR_FILENO)), start_(now()) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(double f) {
    if (!enabled_ || finished_) return;
    const int width = 40;
    int filled = int(f * width + 0.5);
    double elapsed = now() - start_;
    // f is the share of samples done, so the time left is the samples left at the rate so far.
    char left[32] = "";
    if (f > 0.005 && f < 1) std::snprintf(left, sizeof left, ", ~%.1f s left", elapsed * (1 - f) / f);
    std::fprintf(stderr, "\r%s [%-*s] %5.1f%%  %6.1f s elapsed%s \033[K", label_.c_str(), width,
                 std::string(filled, '#').c_str(), 100 * f, elapsed, left);
    std::fflush(stderr);
}

void ProgressBar::finish() {
    if (!enabled_ || finished_) return;
    finished_ = true;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
}

}  // namespace terrell::cli
