// How `terrell bench` times things. Every measurement is the MEDIAN of --repeat runs, and the
// runs of the different kinds are interleaved (round k runs every kind once) so that the load
// other jobs put on a shared machine drifts over all kinds alike; the median, unlike the best
// run, is not the one run that happened to find the machine idle.
#pragma once
#include <algorithm>
#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace terrell::cli {

inline double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

inline double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Kinds of run added once, then run round-robin. A kind either is timed here (add) or reports
// its own seconds (addTimed: a render's own clock, which leaves out building its film).
class Interleaved {
public:
    int add(std::function<void()> run) {
        return addTimed([run] {
            auto t0 = std::chrono::steady_clock::now();
            run();
            return secondsSince(t0);
        });
    }
    int addTimed(std::function<double()> run) {
        kinds_.push_back(std::move(run));
        seconds_.emplace_back();
        return int(kinds_.size()) - 1;
    }
    void run(int rounds) {
        for (int r = 0; r < rounds; ++r)
            for (size_t k = 0; k < kinds_.size(); ++k) seconds_[k].push_back(kinds_[k]());
    }
    double median(int kind) const { return cli::median(seconds_[kind]); }
    // The median over rounds of kind a's time over kind b's in the same round: a ratio of runs
    // made moments apart, which a load that changes between rounds moves less than the ratio
    // of the two medians.
    double medianRatio(int a, int b) const {
        std::vector<double> r;
        for (size_t i = 0; i < seconds_[a].size() && i < seconds_[b].size(); ++i)
            r.push_back(seconds_[a][i] / seconds_[b][i]);
        return cli::median(r);
    }

private:
    std::vector<std::function<double()>> kinds_;
    std::vector<std::vector<double>> seconds_;
};

}  // namespace terrell::cli
