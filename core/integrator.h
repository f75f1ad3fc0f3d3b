// Unidirectional spectral path tracer with next-event estimation and MIS, following the
// recipe of physics.md 4.4 for every vertex: enter the rest frame of the body hit (step 1),
// add its emission (4), estimate direct light (5), sample the next direction and leave the
// rest frame (3). For a scene at rest every frame change is the identity.
#pragma once
#include "core/camera.h"
#include "core/model.h"
#include "core/intersect.h"
#include "core/rest_frame_hit.h"
#include "core/sampler.h"

namespace terrell {

struct IntegratorSettings {
    int maxDepth = 8;          // bounces; 1 = direct lighting only
    int rouletteDepth = 3;     // Russian roulette from this depth on
    // Next-event estimation with MIS (default). Off, emitters are found by BSDF sampling
    // alone: a second, independent estimator of the same integral, which the tests compare
    // against the first to check every light-sampling pdf and frame conversion.
    bool lightSampling = true;
    ModelSettings model;       // geometry strategy and Doppler rule (core/model.h)
};

// What the first visible surface tells the AOVs.
struct FirstHit {
    bool hit = false;
    double depth = 0;          // world look-back distance s
    Vec3 normal;               // shading normal (rest frame, world axes)
    int object = -1;           // glTF node index
    double doppler = 1;        // D = ν_camera / ν_rest = 1/ρ
    double time = 0;           // world time of the emission event t_c − s
};

struct PathSample {
    SampledSpectrum radiance;  // at the camera wavelengths, camera frame
    FirstHit first;
    int rays = 0;              // BVH queries (per group) made for this path, for throughput
};

class PathIntegrator {
public:
    PathIntegrator(const Scene& scene, const IntegratorSettings& settings, double cameraTime = 0);

    // cameraLambda may have its secondary wavelengths terminated (dispersion). coverage, when
    // given, receives the snapshot statistics of the camera ray.
    PathSample trace(const CameraRay& ray, SampledWavelengths& cameraLambda, Sampler& sampler,
                     SnapshotCoverage* coverage = nullptr) const;
    const VisibilityQuery& query() const { return query_; }

private:
    struct PreviousVertex {
        bool specular = true;     // camera or delta lobe: no MIS against lights
        double pdf = 0;           // solid-angle pdf of the direction, in that vertex's frame
        double rhoToWorld = 1;    // ν_world / ν_vertex of the photon on the segment
        double environmentPdf = 0; // pdf with which sky sampling there picks the direction
    };

    // What the Doppler rule makes of a hit: the wavelengths the surface is shaded and emits
    // at, the factor on its emission and direct light (the paper's D_p; the exact rule puts
    // ρ⁻⁵ into the throughput instead), and the AOV's D.
    struct SurfaceShift {
        SampledWavelengths lambda;
        double factor = 1;
        double doppler = 1;
    };
    bool shadesInRestFrame(int group) const;
    // The boost from the world to the frame a hit is shaded in (identity unless exact Doppler).
    const Boost& shadingBoost(const RestFrameHit& h) const;
    SurfaceShift enterSurface(const RestFrameHit& h, const SampledWavelengths& lambda,
                              SampledSpectrum& beta) const;
    // Direction and ρ of the next segment in the world; updates its λ and the throughput.
    FrameChange leaveSurface(const RestFrameHit& h, const Vec3& wi, bool delta,
                             const SurfaceShift& shift, SampledWavelengths& lambda,
                             SampledSpectrum& beta) const;

    SampledSpectrum environmentRadiance(const SampledWavelengths& worldLambda) const;
    // Sky sampling: cosine-weighted about the normal on the side the path arrived from.
    static Vec3 viewerSideNormal(const RestFrameHit& h);
    double environmentDirectionPdf(const Vec3& wi, const Vec3& viewerSideNormal) const;
    SampledSpectrum emittedAtHit(const RestFrameHit& h, const SampledWavelengths& restLambda,
                                 const PreviousVertex& prev) const;
    // Each returns the unweighted contribution (to be multiplied by the path throughput) and
    // adds the BVH queries it made to `rays`.
    SampledSpectrum sampleDirectLight(const RestFrameHit& h, const Bsdf& bsdf, const Frame& frame,
                                      const SampledWavelengths& restLambda, Sampler& sampler,
                                      int& rays) const;
    SampledSpectrum directFromPunctual(const RestFrameHit& h, const LightDesc& light,
                                       const Bsdf& bsdf, const Frame& frame,
                                       const SampledWavelengths& restLambda, int& rays) const;
    SampledSpectrum directFromTriangle(const RestFrameHit& h, const TriangleLight& light,
                                       double pickPdf, const Bsdf& bsdf, const Frame& frame,
                                       const SampledWavelengths& restLambda, Sampler& sampler,
                                       int& rays) const;
    SampledSpectrum directFromEnvironment(const RestFrameHit& h, const Bsdf& bsdf,
                                          const Frame& frame, const SampledWavelengths& restLambda,
                                          Sampler& sampler, int& rays) const;

    const Scene& scene_;
    IntegratorSettings settings_;
    VisibilityQuery query_;
    double eps_;
};

inline double powerHeuristic(double a, double b) {
    if (std::isinf(a)) return 1;
    double a2 = a * a, b2 = b * b;
    return a2 + b2 > 0 ? a2 / (a2 + b2) : 0;
}

}  // namespace terrell
