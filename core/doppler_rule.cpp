#include "core/doppler_rule.h"

#include "core/scene.h"
#include "core/sfarti2009.h"

namespace terrell {

namespace {

const Boost kWorld;  // the identity: shading in the world frame

class ExactDoppler final : public DopplerRule {
public:
    explicit ExactDoppler(const Scene& scene) : DopplerRule(scene, true, false) {}
    const char* name() const override { return "exact"; }
};

class PaperDoppler final : public DopplerRule {
public:
    explicit PaperDoppler(const Scene& scene) : DopplerRule(scene, false, true) {}
    const char* name() const override { return "paper"; }

private:
    Vec3 shadingNormal(int g, const Vec3& n) const override {
        return sfarti2009::normal(n, scene_.groups()[g].boost().beta());  // (2.5), (2.6)
    }
    double reemission(int g, const Vec3& towardsReceiver) const override {
        return sfarti2009::dopplerFactorPaper(scene_.groups()[g].boost().beta(), towardsReceiver);
    }
};

class NoDoppler final : public DopplerRule {
public:
    explicit NoDoppler(const Scene& scene) : DopplerRule(scene, false, false) {}
    const char* name() const override { return "none"; }
    FrameChange fromCamera(const CameraRay& ray) const override { return {ray.direction, 1.0}; }
};

}  // namespace

const Boost& DopplerRule::shadingFrame(int group) const {
    return inRestFrame_ ? scene_.groups()[size_t(group)].boost() : kWorld;
}

void DopplerRule::enter(const RestFrameHit& h, const SampledWavelengths& worldLambda,
                        SampledSpectrum& throughput, ShadingPoint* out) const {
    ShadingPoint& p = *out;
    p.frame = &shadingFrame(h.group);
    p.fromWorld = p.frame->lookToRest(h.look);
    p.wo = -p.fromWorld.direction;
    p.received = inDestination(worldLambda, p.fromWorld);
    if (!p.fromWorld.unshifted()) throughput *= p.fromWorld.radianceFactor();
    // The receiver of light leaving this surface is where the ray came from: −d in the world.
    p.reemission = reshapes_ ? reemission(h.group, -h.look) : 1.0;
    p.lambda = p.reemission == 1.0 ? p.received : p.received.scaled(p.reemission);
    p.doppler = p.reemission / p.fromWorld.rho;
    p.geometry = h.rest;
    if (reshapes_) {
        p.geometry.ng = shadingNormal(h.group, h.rest.ng);
        p.geometry.ns = shadingNormal(h.group, h.rest.ns);
    }
    if (dot(p.geometry.ns, p.geometry.ng) < 0) p.geometry.ns = -p.geometry.ns;
    p.local = Frame(p.geometry.ns);
    p.woLocal = p.local.toLocal(p.wo);
}

FrameChange DopplerRule::leave(const ShadingPoint& p, const Vec3& look, bool delta,
                               SampledWavelengths& worldLambda, SampledSpectrum& throughput) const {
    FrameChange out = p.outgoing(look);
    worldLambda = inDestination(delta ? p.received : p.lambda, out);
    if (!out.unshifted()) throughput *= out.radianceFactor();
    if (!delta && p.reemission != 1.0) throughput *= p.reemission;
    return out;
}

DopplerRule::Received DopplerRule::fromEmitter(const ShadingPoint& p, int e,
                                               const FrameChange& emitterToWorld,
                                               const FrameChange& incident) const {
    // The only frame a rule shades in besides the world is a body's rest frame, so the photon's
    // frequency ratio between the two shading frames is ν_p/ν_world · (ν_world/ν_emitter or 1).
    double worldOverEmitter = shadingFrame(e).isIdentity() ? 1.0 : emitterToWorld.rho;
    FrameChange emitterToShading{incident.direction, incident.rho * worldOverEmitter};
    double D = reshapes_ ? reemission(e, -emitterToWorld.direction) : 1.0;
    SampledWavelengths l = inSource(p.lambda, emitterToShading);
    return {D == 1.0 ? l : l.scaled(D), emitterToShading.receivedRadianceFactor() * D};
}

std::unique_ptr<DopplerRule> makeDopplerRule(const Scene& scene, DopplerModel model) {
    switch (model) {
    case DopplerModel::Exact: return std::make_unique<ExactDoppler>(scene);
    case DopplerModel::Paper: return std::make_unique<PaperDoppler>(scene);
    case DopplerModel::None: return std::make_unique<NoDoppler>(scene);
    }
    return nullptr;
}

}  // namespace terrell
