// Bilinear texture lookup with glTF wrap modes. Colour textures are decoded from sRGB once,
// at scene build, so lookups are linear.
#pragma once
#include <array>
#include <cmath>

#include "core/scene_desc.h"

namespace terrell {

// The largest image the loader decodes, a glTF texture or an environment map: bounded so that a
// file cannot ask for more memory than a scene may sensibly hold.
inline constexpr int kMaxImageSide = 32768;
inline constexpr long long kMaxImageTexels = 1LL << 27;  // width × height
inline bool imageSizeInRange(long long w, long long h) {
    return w > 0 && h > 0 && w <= kMaxImageSide && h <= kMaxImageSide && w * h <= kMaxImageTexels;
}

inline double srgbToLinear(double v) {
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

inline int wrapTexel(int i, int n, bool repeat, bool mirror) {
    if (mirror) {
        int period = 2 * n;
        i = ((i % period) + period) % period;
        return i < n ? i : period - 1 - i;
    }
    if (repeat) return ((i % n) + n) % n;
    return std::clamp(i, 0, n - 1);
}

// Bilinear weights between texel centres of a width × height image at (u, v) ∈ [0, 1]²: calls
// fetch(x, y, weight) for the four neighbouring texels, in a fixed order, with x, y not yet
// wrapped or clamped (the caller's wrap modes do that).
template <class Fetch>
inline void bilinearTexels(int width, int height, double u, double v, Fetch&& fetch) {
    double x = u * width - 0.5, y = v * height - 0.5;
    int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    double fx = x - x0, fy = y - y0;
    fetch(x0, y0, (1 - fx) * (1 - fy));
    fetch(x0 + 1, y0, fx * (1 - fy));
    fetch(x0, y0 + 1, (1 - fx) * fy);
    fetch(x0 + 1, y0 + 1, fx * fy);
}

// RGBA at (u, v); missing channels read as glTF expects (grey replicated, alpha 1).
inline std::array<double, 4> sampleTexture(const TextureDesc& t, double u, double v) {
    std::array<double, 4> out{0, 0, 0, 1};
    if (t.width <= 0 || t.height <= 0) return out;
    auto fetch = [&](int x, int y, std::array<double, 4>& acc, double w) {
        x = wrapTexel(x, t.width, t.wrapRepeatS, t.mirrorS);
        y = wrapTexel(y, t.height, t.wrapRepeatT, t.mirrorT);
        const float* p = &t.texels[(size_t(y) * t.width + x) * t.channels];
        double c[4] = {p[0], t.channels > 1 ? p[1] : p[0], t.channels > 2 ? p[2] : p[0],
                       t.channels > 3 ? p[3] : (t.channels == 2 ? p[1] : 1.0)};
        for (int k = 0; k < 4; ++k) acc[k] += w * c[k];
    };
    out = {0, 0, 0, 0};
    if (t.nearest) {
        double x = u * t.width - 0.5, y = v * t.height - 0.5;
        fetch(int(std::floor(x + 0.5)), int(std::floor(y + 0.5)), out, 1.0);
        return out;
    }
    bilinearTexels(t.width, t.height, u, v, [&](int x, int y, double w) { fetch(x, y, out, w); });
    return out;
}
inline std::array<double, 4> sampleTexture(const TextureDesc& t, const Vec2& uv) {
    return sampleTexture(t, uv.x, uv.y);
}

}  // namespace terrell
