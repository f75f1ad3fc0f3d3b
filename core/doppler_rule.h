// How wavelengths and radiance change at the surface of a moving body: the Doppler half of a
// model (core/model.h), chosen once per render.
//   exact (physics.md 4.4): every body is shaded in its rest frame. The frame changes of
//     core/lorentz.h shift λ and scale radiance by ρ⁻⁵ on the way in and out, for specular and
//     diffuse bounces alike, and light sampling receives emitters and lamps through the same
//     changes (radiance ρ⁵, delta irradiance ρ³).
//   paper (physics.md 5): bodies are shaded in the world frame with the paper's normal (2.5);
//     a moving body re-emits what it receives at λ_object = D_p λ with radiance × D_p,
//     D_p = γ(1 + β cos ψ), ψ the world-frame angle between β and the direction from the
//     surface to the receiver of the bounce, under every geometry. A bounce through a delta
//     lobe (mirror, glass, glTF transmission) is specular and unshifted (3.3, 4.2); every other
//     lobe, glTF's GGX at any roughness included, is diffuse (3.6, 4.1).
//   none: shaded in the world frame with the rest normals; nothing is shifted or scaled.
// The recipe is one for all three: a rule only says which frame a body is shaded in (its rest
// frame or the world), the normal it shades with, and its re-emission factor.
#pragma once
#include <memory>

#include "core/camera.h"
#include "core/model.h"
#include "core/rest_frame_hit.h"
#include "core/shading_point.h"

namespace terrell {

class Scene;

class DopplerRule {
public:
    virtual ~DopplerRule() = default;
    virtual const char* name() const = 0;  // the --doppler value

    // physics.md 4.4 step 1: the hit in its shading frame, the path's throughput carried in;
    // written in place, every field.
    void enter(const RestFrameHit& hit, const SampledWavelengths& worldLambda,
               SampledSpectrum& throughput, ShadingPoint* out) const;
    // Step 3: a direction sampled at the shading point (through a delta lobe or not) leaves into
    // the world. Returns its world direction and ρ = ν_world/ν_shading; updates the world
    // wavelengths and the throughput.
    FrameChange leave(const ShadingPoint& p, const Vec3& look, bool delta,
                      SampledWavelengths& worldLambda, SampledSpectrum& throughput) const;

    // Step 5: what the shading point receives from an emitter of group `emitterGroup`, found
    // along `incident` (a world look direction seen in the shading frame), the photon having
    // left the emitter's rest frame with `emitterToWorld` (ρ = ν_world/ν_emitter): the
    // emitter's rest-frame radiance at `lambda`, times `factor`.
    struct Received {
        SampledWavelengths lambda;
        double factor = 1;
    };
    Received fromEmitter(const ShadingPoint& p, int emitterGroup, const FrameChange& emitterToWorld,
                         const FrameChange& incident) const;

    // The camera's frame change of a camera ray (physics.md 10): its aberrated direction always,
    // and its ρ = ν_world/ν_camera where the rule shifts light (`none` shifts nothing, so the
    // moving observer sees aberration alone).
    virtual FrameChange fromCamera(const CameraRay& ray) const { return ray.toWorld(); }

protected:
    // inRestFrame: bodies are shaded in their rest frames (else in the world). reshapes: the
    // rule overrides shadingNormal and reemission (the paper's). Those of the others are the
    // identity, which enter() and fromEmitter() then take as it is instead of asking for it
    // (virtual calls at every bounce).
    DopplerRule(const Scene& scene, bool inRestFrame, bool reshapes)
        : scene_(scene), inRestFrame_(inRestFrame), reshapes_(reshapes) {}
    // The frame group g's bodies are shaded in: their rest frame or the world (identity).
    const Boost& shadingFrame(int group) const;
    virtual Vec3 shadingNormal(int group, const Vec3& restNormal) const { return restNormal; }
    // Factor of re-emission towards a receiver in world direction towardsReceiver.
    virtual double reemission(int group, const Vec3& towardsReceiver) const { return 1.0; }

    const Scene& scene_;
    const bool inRestFrame_, reshapes_;
};

std::unique_ptr<DopplerRule> makeDopplerRule(const Scene& scene, DopplerModel model);

}  // namespace terrell
