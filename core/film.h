// The image being made: per-pixel sums of the XYZ estimates (physics.md 8) and of the AOVs.
// Each pixel is only ever written by one thread at a time and passes are summed in order,
// so the result does not depend on the thread count.
#pragma once
#include <string>
#include <vector>

#include "core/integrator.h"
#include "spectral/cie.h"

namespace terrell {

struct AovSet {
    bool alpha = false, depth = false, normal = false, object = false, doppler = false,
         time = false;
    // "alpha,depth,normal,object,doppler,time"; throws InputError on an unknown name.
    static AovSet parse(const std::string& list);
    std::string names() const;
};

class Film {
public:
    Film(int width, int height, AovSet aovs);

    int width() const { return width_; }
    int height() const { return height_; }
    const AovSet& aovs() const { return aovs_; }
    void addSample(int x, int y, const XYZ& xyz, const FirstHit& first);

    // Averages over the samples each pixel received.
    std::vector<float> xyz() const;             // interleaved, width*height*3
    std::vector<float> alpha() const;
    std::vector<float> depth() const;
    std::vector<float> normal(int axis) const;
    std::vector<float> object() const;
    std::vector<float> doppler() const;
    std::vector<float> time() const;

private:
    struct Pixel {
        double X = 0, Y = 0, Z = 0;
        unsigned samples = 0, hits = 0;
        double depth = 0, doppler = 0, time = 0;
        Vec3 normal;
        int object = -1;
    };
    template <class F>
    std::vector<float> channel(F f) const;

    int width_, height_;
    AovSet aovs_;
    std::vector<Pixel> pixels_;
};

}  // namespace terrell
