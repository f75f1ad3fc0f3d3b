#include "core/film.h"

#include <sstream>

#include "core/error.h"

namespace terrell {

AovSet AovSet::parse(const std::string& list) {
    AovSet a;
    std::stringstream ss(list);
    std::string name;
    while (std::getline(ss, name, ',')) {
        if (name.empty()) continue;
        if (name == "alpha") a.alpha = true;
        else if (name == "depth") a.depth = true;
        else if (name == "normal") a.normal = true;
        else if (name == "object") a.object = true;
        else if (name == "doppler") a.doppler = true;
        else if (name == "time") a.time = true;
        else
            throw InputError("--aov: '" + name +
                             "': unknown AOV (known: alpha, depth, normal, object, doppler, time)");
    }
    return a;
}

std::string AovSet::names() const {
    std::string s;
    auto add = [&](bool on, const char* n) {
        if (on) s += (s.empty() ? "" : ",") + std::string(n);
    };
    add(alpha, "alpha");
    add(depth, "depth");
    add(normal, "normal");
    add(object, "object");
    add(doppler, "doppler");
    add(time, "time");
    return s;
}

Film::Film(int width, int height, AovSet aovs)
    : width_(width), height_(height), aovs_(aovs), pixels_(size_t(width) * height) {}

void Film::addSample(int x, int y, const XYZ& xyz, const FirstHit& first) {
    Pixel& p = pixels_[size_t(y) * width_ + x];
    p.X += xyz.x;
    p.Y += xyz.y;
    p.Z += xyz.z;
    if (first.hit) {
        if (p.hits == 0) p.object = first.object;  // the first sample's node: deterministic
        ++p.hits;
        p.depth += first.depth;
        p.doppler += first.doppler;
        p.time += first.time;
        p.normal += first.normal;
    }
    ++p.samples;
}

template <class F>
std::vector<float> Film::channel(F f) const {
    std::vector<float> out(pixels_.size());
    for (size_t i = 0; i < pixels_.size(); ++i) out[i] = float(f(pixels_[i]));
    return out;
}

std::vector<float> Film::xyz() const {
    std::vector<float> out(pixels_.size() * 3);
    for (size_t i = 0; i < pixels_.size(); ++i) {
        const Pixel& p = pixels_[i];
        double w = p.samples ? 1.0 / p.samples : 0.0;
        out[3 * i] = float(p.X * w);
        out[3 * i + 1] = float(p.Y * w);
        out[3 * i + 2] = float(p.Z * w);
    }
    return out;
}

std::vector<float> Film::alpha() const {
    return channel([](const Pixel& p) { return p.samples ? double(p.hits) / p.samples : 0.0; });
}
// Averages over the samples that hit something; 0 where nothing was hit (no Inf written).
std::vector<float> Film::depth() const {
    return channel([](const Pixel& p) { return p.hits ? p.depth / p.hits : 0.0; });
}
std::vector<float> Film::doppler() const {
    return channel([](const Pixel& p) { return p.hits ? p.doppler / p.hits : 0.0; });
}
std::vector<float> Film::time() const {
    return channel([](const Pixel& p) { return p.hits ? p.time / p.hits : 0.0; });
}
std::vector<float> Film::normal(int axis) const {
    return channel([axis](const Pixel& p) {
        double len = length(p.normal);
        return len > 0 ? p.normal[axis] / len : 0.0;
    });
}
std::vector<float> Film::object() const {
    return channel([](const Pixel& p) { return double(p.object); });
}

}  // namespace terrell
