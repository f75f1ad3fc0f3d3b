#include "core/environment.h"

#include <array>
#include <cmath>

#include "core/texture.h"
#include "spectral/rgb_sampled.h"

namespace terrell {

struct Environment::Map {
    int width = 0, height = 0;
    std::shared_ptr<const std::vector<float>> rgb;
    double scale = 1, cosA = 1, sinA = 0;
    Distribution2D distribution;
    // The RGB illuminant's D65 data, under the map's name: counts the lookups of every texel's
    // illuminant, as textured emission does (physics.md 7).
    Spectrum lookups;

    const float* texel(int x, int y) const {
        x = ((x % width) + width) % width;  // wraps in u
        y = std::clamp(y, 0, height - 1);   // clamped in v
        return &(*rgb)[(size_t(y) * size_t(width) + size_t(x)) * 3];
    }
    // Bilinear between texel centres (core/texture.h), (u, v) in [0, 1]².
    std::array<double, 3> bilinear(double u, double v) const {
        std::array<double, 3> out{0, 0, 0};
        bilinearTexels(width, height, u, v, [&](int x, int y, double w) {
            const float* t = texel(x, y);
            for (int c = 0; c < 3; ++c) out[size_t(c)] += w * t[c];
        });
        return out;
    }
    // World look -> (u, v) and sin θ of the map's frame: R_y(−α) d.
    Vec2 uvOf(const Vec3& d, double* sinTheta) const {
        double x = d.x * cosA - d.z * sinA, z = d.x * sinA + d.z * cosA;
        double y = std::clamp(d.y, -1.0, 1.0);
        *sinTheta = std::sqrt(std::max(0.0, x * x + z * z));
        double u = 0.5 + std::atan2(z, x) * (0.5 * kInvPi);
        if (u >= 1) u -= 1;
        return {std::max(0.0, u), std::acos(y) * kInvPi};
    }
    // (u, v) -> world look: R_y(α) d.
    Vec3 lookOf(const Vec2& uv, double* sinTheta) const {
        double theta = kPi * uv.y, phi = 2 * kPi * (uv.x - 0.5);
        double s = std::sin(theta);
        double x = s * std::cos(phi), z = s * std::sin(phi);
        *sinTheta = s;
        return {x * cosA + z * sinA, std::cos(theta), -x * sinA + z * cosA};
    }
};

namespace {
double luminanceOf(const float* t) { return rec709Luminance(t[0], t[1], t[2]); }
}  // namespace

Environment::Environment(bool hasEnvironment, const Spectrum& uniform, const EnvironmentMapDesc& m) {
    if (!hasEnvironment) return;
    if (m.width <= 0 || m.height <= 0 || !m.rgb ||
        m.rgb->size() != size_t(m.width) * size_t(m.height) * 3) {
        uniform_ = uniform;
        black_ = uniform_.isBlack();
        meanLuminance_ = uniform_.luminance();
        return;
    }
    auto map = std::make_shared<Map>();
    map->width = m.width;
    map->height = m.height;
    map->rgb = m.rgb;
    map->scale = m.scale;
    const double a = m.rotationDegrees * (kPi / 180);
    map->cosA = std::cos(a);
    map->sinA = std::sin(a);
    map->lookups = Spectrum::rgbIlluminant(1, 1, 1);
    map->lookups.setName(m.name);

    // Each texel's weight: the mean of the bilinear luminance over it, a tensor product of
    // (1/8, 3/4, 1/8) over its neighbours (wrapped in u, clamped in v), > 0 wherever a lookup
    // inside it is; times sin θ at its centre. The mean luminance: each texel over its
    // solid angle (2π/W)(cos θ₀ − cos θ₁).
    const int W = m.width, H = m.height;
    const double stencil[3] = {0.125, 0.75, 0.125};
    std::vector<double> weights(size_t(W) * size_t(H));
    double total = 0;
    for (int y = 0; y < H; ++y) {
        const double sinTheta = std::sin(kPi * (y + 0.5) / H);
        const double rowSolidAngle =
            (2 * kPi / W) * (std::cos(kPi * y / H) - std::cos(kPi * (y + 1) / H));
        for (int x = 0; x < W; ++x) {
            double mean = 0;
            for (int j = 0; j < 3; ++j)
                for (int i = 0; i < 3; ++i)
                    mean += stencil[j] * stencil[i] * luminanceOf(map->texel(x + i - 1, y + j - 1));
            weights[size_t(y) * size_t(W) + size_t(x)] = mean * sinTheta;
            total += luminanceOf(map->texel(x, y)) * rowSolidAngle;
        }
    }
    meanLuminance_ = total * m.scale / (4 * kPi);
    map->distribution = Distribution2D(weights, size_t(W), size_t(H));
    black_ = m.scale == 0 || map->distribution.empty();
    map_ = std::move(map);
}

SampledSpectrum Environment::radiance(const Vec3& look, const SampledWavelengths& l) const {
    if (!map_) return uniform_.sample(l);
    double sinTheta;
    Vec2 uv = map_->uvOf(look, &sinTheta);
    std::array<double, 3> c = map_->bilinear(uv.x, uv.y);
    map_->lookups.countLookups(l);
    const double s = map_->scale;
    return sampleRgbIlluminant(c[0] * s, c[1] * s, c[2] * s, l);
}

Environment::Sample Environment::sample(const Vec2& u) const {
    Distribution2D::Sample s = map_->distribution.sample(u);
    double sinTheta;
    Vec3 look = map_->lookOf(s.p, &sinTheta);
    if (sinTheta <= 0 || s.density <= 0) return {look, 0.0};
    return {look, s.density / (2 * kPi * kPi * sinTheta)};
}

double Environment::pdf(const Vec3& look) const {
    double sinTheta;
    Vec2 uv = map_->uvOf(look, &sinTheta);
    if (sinTheta <= 0) return 0;
    return map_->distribution.density(uv) / (2 * kPi * kPi * sinTheta);
}

}  // namespace terrell
