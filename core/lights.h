// Light sources: KHR punctual lights and the environment (at rest in the world frame) and the
// triangles of emissive meshes (at rest in their group's frame), and the choice among them
// for next-event estimation.
#pragma once
#include <array>
#include <vector>

#include "core/distribution.h"
#include "core/lorentz.h"
#include "core/rest_mesh.h"
#include "core/scene_desc.h"

namespace terrell {

// Each light samples itself for next-event estimation, in the frame it rests in (the world for
// punctual lights and the sky, its group's rest frame for an emitting triangle); the integrator
// carries what it offers into the receiver's frame (physics.md 4.4 step 5).

// A KHR punctual light (point, spot, directional), at rest in the world.
class PunctualLight {
public:
    explicit PunctualLight(const LightDesc& desc);

    // What the light gives world point x: the look from x towards it, the distance to it (∞ for
    // a directional light) and the geometric factor of its irradiance there (1/d² times the
    // spot's falloff, 1 for a directional light). False where it gives nothing.
    struct Incidence {
        Vec3 look;
        double distance = 0;
        double falloff = 1;
    };
    bool illuminate(const Vec3& x, Incidence* out) const;
    const Spectrum& spectrum() const { return desc_->spectrum; }

private:
    const LightDesc* desc_;        // the scene's
    double cosOuter_ = 0, cosInner_ = 0;  // the spot's cones, worked out once
};

// One triangle of an emissive mesh, at rest in its group's frame.
struct TriangleLight {
    int mesh = -1;
    int prim = -1;
    double area = 0;  // rest-frame area
    // sides · π · area (two sides when the material emits from its back): the light's power is
    // this times its luminance.
    double powerPerLuminance = 0;

    // A point uniform in area for u ∈ [0, 1)²: its rest-frame position, the triangle's normal
    // and the point's uv (zero without uvs).
    struct Point {
        Vec3 position, normal;
        Vec2 uv;
    };
    Point sample(const RestMesh& mesh, const Vec2& u) const;
};

enum class LightType { Punctual, Triangle, Environment };

struct LightRef {
    LightType type;
    int index;  // into Scene::punctualLights() or Scene::triangleLights(); unused for the sky
};

class Scene;

// Where next-event estimation happens: the shading point's world event and the frame its body
// is shaded in (the Doppler rule's), which together say how a moving emitter's light arrives.
struct LightReceiver {
    Event event;
    const Boost* frame = nullptr;  // world -> shading frame
};

// Chooses the light for next-event estimation, among the lights the render's visibility
// strategy can sample: outside the exact light cone a moving emitter has no rest frame to be
// sampled in at a known time, so it gets probability 0 and is found by BSDF sampling alone
// (MIS then gives such a hit full weight).
//
// By power: a scene whose sampled lights all rest in the world picks by rest-frame power, the
// same at every shading point, at no cost. A moving emitter delivers its power beamed and
// shifted: where its photons arrive with D = ν_receiver/ν_emitter, light sampling's estimate
// scales as D³ Le(D λ) (radiance ρ⁵ over the pdf's ρ², physics.md 4.3–4.4), so the luminance
// it delivers is D³ ∫ Le(D λ) ȳ(λ) dλ instead of ∫ Le ȳ dλ — D² of the bolometric power, and far
// more than that for a red emitter shifted into the visible. Rest-power picking starves the
// receivers it beams onto, and they sparkle. So the emitters of each moving group are one
// class per material, whose power at D is tabulated once; a receiver evaluates D once per
// group, along the look towards the centre of the group's emitters at their retarded
// position, and chooses class c with probability ½ P_c(1) / Σ P(1) + ½ P_c(D_c) / Σ P(D);
// the world's lights are one class with D = 1. The rest-power half keeps every light at least
// half of what rest power gives it, whatever the centre misses on a large or near body.
// Within a class, by power (area).
class LightSampler {
public:
    LightSampler(const Scene& scene, bool movingEmitters);
    bool empty() const { return empty_; }

    // The classes' probabilities at one receiver, worked out once per shading point for its
    // light sample, the sky's pdf there and the MIS weight of an emitter its bounce then hits.
    // Empty (and free) when nothing sampled moves.
    class AtReceiver {
    public:
        double operator[](size_t c) const { return c < kInline ? inline_[c] : more_[c - kInline]; }

    private:
        friend class LightSampler;
        static constexpr size_t kInline = 8;
        std::array<double, kInline> inline_{};
        std::vector<double> more_;  // a scene with more classes than kInline
        size_t size_ = 0;
    };
    // Written in place: a path keeps two and alternates, the last bounce's for an emitter's MIS
    // weight, this one's for the light sample.
    void at(const LightReceiver& r, AtReceiver* out) const;
    AtReceiver at(const LightReceiver& r) const {
        AtReceiver here;
        at(r, &here);
        return here;
    }

    struct Choice {
        size_t light;        // index into Scene::lights()
        double probability;  // of choosing it, at this receiver
    };
    // The light for u in [0, 1).
    Choice sample(double u, const AtReceiver& here) const;
    double probability(size_t lightIndex, const AtReceiver& here) const;

private:
    // The lights of one material on one moving group (or all of the world's), chosen among
    // themselves by power.
    struct LightClass {
        std::vector<size_t> lights;
        Distribution1D byPower;
        double power = 0;             // at rest (D = 1)
        int body = -1;                // into bodies_; -1 for the world's lights
        std::vector<double> shifted;  // power at D = 2^(k·kStep − kRange), k = 0 … kCount − 1
    };
    // A moving group's emitters: where they are, to look at them from a receiver.
    struct MovingBody {
        const Boost* frame = nullptr;  // world -> their rest frame
        Vec3 centreAtZero;             // world position at t = 0 of their bounds' centre
    };
    static constexpr double kRange = 8, kStep = 0.125;  // log2 D over [−8, 8]
    static constexpr int kCount = 129;
    // Class c's power at grid position x = (log₂ D + kRange) / kStep, interpolated.
    double powerAt(const LightClass& c, double x) const;

    Distribution1D restPower_;         // all lights; the whole story when nothing sampled moves
    std::vector<LightClass> classes_;  // empty when nothing sampled moves
    std::vector<MovingBody> bodies_;
    std::vector<int> classOf_;         // per light
    std::vector<double> withinClass_;  // per light: its probability inside its class
    bool empty_ = true;
};

// Spot falloff of KHR_lights_punctual, smooth between the outer and inner cone: cd is the cosine
// between the spot's axis and the direction from the light.
double spotFalloff(double cd, double cosOuter, double cosInner);

}  // namespace terrell
