// Unidirectional spectral path tracer with next-event estimation and MIS, following the
// recipe of physics.md 4.4 for every vertex: find the hit (the model's visibility strategy),
// enter the frame the body is shaded in (its Doppler rule, step 1), add its emission (4),
// estimate direct light (5), sample the next direction and leave (3). The same code serves
// every combination of the model's switches; for a scene at rest every frame change is the
// identity and it is a plain path tracer.
#pragma once
#include <string>

#include "core/camera.h"
#include "core/doppler_rule.h"
#include "core/model.h"
#include "core/path_vertex.h"
#include "core/sampler.h"
#include "core/visibility.h"

namespace terrell {

// How a vertex's light from emitters and the sky is estimated (--light-sampling): next-event
// estimation and BSDF sampling combined by MIS (`mis`, the default), BSDF sampling alone
// (`bsdf`; point, spot and directional lights, which no BSDF sample can find, are still
// sampled), or next-event estimation alone wherever it can sample the emitter (`light`; BSDF
// sampling still finds what light sampling cannot: moving emitters off the light cone, and
// whatever a delta lobe sees). Three unbiased estimators of one integral, which the tests hold
// against each other and against closed forms to check every pdf and frame conversion; users
// can do the same on their own scenes. One rule serves all three: Veach's multi-sample power
// heuristic, (n_i p_i)² / Σ_j (n_j p_j)², with each strategy's sample count n ∈ {0, 1}.
struct LightSampling {
    double lightSamples = 1, bsdfSamples = 1;

    // "mis", "bsdf" or "light"; InputError naming the option otherwise.
    static LightSampling named(const std::string& option, const std::string& value);
    const char* name() const;
    bool samplesLights() const { return lightSamples > 0; }
    // The MIS weight of a light sample (pdfs in one frame), and of a BSDF-sampled direction
    // that finds an emitter or the sky. A strategy the other cannot match (its pdf 0) has
    // weight 1.
    double ofLightSample(double lightPdf, double bsdfPdf) const {
        return weight(lightSamples * lightPdf, bsdfSamples * bsdfPdf);
    }
    double ofBsdfSample(double bsdfPdf, double lightPdf) const {
        return weight(bsdfSamples * bsdfPdf, lightSamples * lightPdf);
    }

private:
    static double weight(double mine, double other);
};

struct IntegratorSettings {
    int maxDepth = 8;          // bounces; 1 = direct lighting only
    int rouletteDepth = 3;     // Russian roulette from this depth on
    LightSampling lightSampling;
};

// What the first visible surface tells the AOVs.
struct FirstHit {
    bool hit = false;
    double depth = 0;          // world look-back distance s
    Vec3 normal;               // shading normal (rest frame, world axes)
    int object = -1;           // glTF node index
    double doppler = 1;        // D = ν_camera / ν_body (the model's)
    double time = 0;           // world time of the emission event t_c − s
};

struct PathSample {
    SampledSpectrum radiance;  // at the camera wavelengths, camera frame
    FirstHit first;
    int rays = 0;              // rays traced for this path (camera, bounce, shadow), for throughput
};

class PathIntegrator {
public:
    PathIntegrator(const Scene& scene, const Model& model, const IntegratorSettings& settings);

    // cameraLambda may have its secondary wavelengths terminated (dispersion). coverage, when
    // given, receives the snapshot statistics of the camera ray.
    PathSample trace(const CameraRay& ray, SampledWavelengths& cameraLambda, const Sampler& sampler,
                     SnapshotCoverage* coverage = nullptr) const;

private:
    struct PreviousVertex {
        bool specular = true;      // camera or delta lobe: no MIS against lights
        double pdf = 0;            // solid-angle pdf of the direction, in that vertex's frame
        double rhoToWorld = 1;     // ν_world / ν_vertex of the photon on the segment
        double environmentPdf = 0; // pdf with which sky sampling there picks the direction
        // The light choice there, for an emitter's MIS weight (set where not specular).
        const LightSampler::AtReceiver* lights = nullptr;
    };

    // Uniform sky sampling: cosine-weighted about the normal on the side the path arrived from.
    static Vec3 viewerSideNormal(const ShadingPoint& p);
    // pick: the probability of having chosen the sky at that shading point.
    static double environmentDirectionPdf(double pick, const Vec3& wi, const Vec3& viewerSideNormal);
    // The pdf, in p's frame, with which sky sampling at p picks the shading-frame direction wi,
    // which leaves into the world as `leave`: the uniform sky's cosine-weighted one, or a map's
    // world pdf converted to p's frame.
    double skyPdf(double pick, const ShadingPoint& p, const Vec3& wi, const FrameChange& leave) const;
    SampledSpectrum emittedAtHit(const PathVertex& v, const PreviousVertex& prev) const;
    // A shadow ray leaving v's surface along world look direction worldLook, which the shading
    // frame sees as `incident` (ShadingPoint::incident).
    WorldRay leaving(const PathVertex& v, const Vec3& worldLook, const FrameChange& incident) const;
    // Each returns the unweighted contribution (to be multiplied by the path throughput) and
    // adds the rays it traced to `rays`. here: the light choice at v (LightSampler::at).
    SampledSpectrum sampleDirectLight(const PathVertex& v, const LightSampler::AtReceiver& here,
                                      const Bsdf& bsdf, const Sampler::BounceSample& u,
                                      int& rays) const;
    SampledSpectrum directFromPunctual(const PathVertex& v, const PunctualLight& light,
                                       const Bsdf& bsdf, int& rays) const;
    SampledSpectrum directFromTriangle(const PathVertex& v, const TriangleLight& light,
                                       double pickPdf, const Bsdf& bsdf, const Vec2& u,
                                       int& rays) const;
    SampledSpectrum directFromEnvironment(const PathVertex& v, double pickPdf, const Bsdf& bsdf,
                                          const Vec2& u, int& rays) const;

    const Scene& scene_;
    const VisibilityStrategy& visibility_;
    const DopplerRule& doppler_;
    const LightSampler& lights_;
    IntegratorSettings settings_;
};

inline double LightSampling::weight(double mine, double other) {
    if (other == 0 || std::isinf(mine)) return 1;
    double a2 = mine * mine, b2 = other * other;
    return a2 / (a2 + b2);
}

}  // namespace terrell
