#pragma once
#include <algorithm>
#include <vector>

namespace terrell {

// Discrete distribution over non-negative weights, sampled by inverting its CDF.
class Distribution1D {
public:
    Distribution1D() = default;
    explicit Distribution1D(const std::vector<double>& weights) : cdf_(weights.size() + 1, 0.0) {
        for (size_t i = 0; i < weights.size(); ++i) cdf_[i + 1] = cdf_[i] + std::max(0.0, weights[i]);
        total_ = cdf_.back();
        if (total_ > 0)
            for (double& c : cdf_) c /= total_;
    }
    bool empty() const { return total_ <= 0; }
    size_t size() const { return cdf_.empty() ? 0 : cdf_.size() - 1; }
    double probability(size_t i) const { return cdf_[i + 1] - cdf_[i]; }
    // Returns the index; *remapped is u rescaled to [0,1) within the chosen bin.
    size_t sample(double u, double* remapped = nullptr) const {
        size_t i = size_t(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin());
        i = std::clamp<size_t>(i, 1, size()) - 1;
        while (probability(i) == 0 && i + 1 < size()) ++i;  // u landed on an empty bin edge
        if (remapped) {
            double p = probability(i);
            *remapped = p > 0 ? std::clamp((u - cdf_[i]) / p, 0.0, 0x1.fffffffffffffp-1) : 0.0;
        }
        return i;
    }

private:
    std::vector<double> cdf_;
    double total_ = 0;
};

}  // namespace terrell
