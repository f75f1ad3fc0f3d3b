#pragma once
#include <algorithm>
#include <vector>

#include "core/vecmath.h"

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

// Piecewise-constant density over [0, 1)², proportional to weights[y · width + x] on the cell
// [x/width, (x+1)/width) × [y/height, (y+1)/height): a row is chosen by its total, then a cell
// within it (pbrt's Distribution2D). Densities are per unit area of [0, 1)².
class Distribution2D {
public:
    Distribution2D() = default;
    Distribution2D(const std::vector<double>& weights, size_t width, size_t height)
        : width_(width), height_(height) {
        std::vector<double> rowTotals(height, 0.0);
        rows_.reserve(height);
        for (size_t y = 0; y < height; ++y) {
            std::vector<double> row(weights.begin() + long(y * width),
                                    weights.begin() + long((y + 1) * width));
            for (double w : row) rowTotals[y] += std::max(0.0, w);
            rows_.emplace_back(row);
        }
        rowOf_ = Distribution1D(rowTotals);
    }
    bool empty() const { return rowOf_.empty(); }

    struct Sample {
        Vec2 p;             // in [0, 1)²
        double density = 0; // per unit area of [0, 1)²
    };
    Sample sample(const Vec2& u) const {
        double uy = 0, ux = 0;
        size_t y = rowOf_.sample(u.y, &uy);
        size_t x = rows_[y].sample(u.x, &ux);
        return {{(double(x) + ux) / double(width_), (double(y) + uy) / double(height_)},
                cellDensity(x, y)};
    }
    double density(const Vec2& p) const {
        size_t x = std::min(size_t(std::max(0.0, p.x) * double(width_)), width_ - 1);
        size_t y = std::min(size_t(std::max(0.0, p.y) * double(height_)), height_ - 1);
        return cellDensity(x, y);
    }

private:
    double cellDensity(size_t x, size_t y) const {
        return rowOf_.probability(y) * rows_[y].probability(x) * double(width_ * height_);
    }

    std::vector<Distribution1D> rows_;
    Distribution1D rowOf_;
    size_t width_ = 0, height_ = 0;
};

}  // namespace terrell
