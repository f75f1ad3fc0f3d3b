#include "core/integrator.h"

#include <cmath>

#include "util/error.h"
#include "core/scene.h"

namespace terrell {

LightSampling LightSampling::named(const std::string& option, const std::string& value) {
    if (value == "mis") return {1, 1};
    if (value == "bsdf") return {0, 1};
    if (value == "light") return {1, 0};
    throw InputError(option + ": '" + value + "': expected mis, bsdf or light");
}

const char* LightSampling::name() const {
    return lightSamples == 0 ? "bsdf" : bsdfSamples == 0 ? "light" : "mis";
}

PathIntegrator::PathIntegrator(const Scene& scene, const Model& model,
                               const IntegratorSettings& settings)
    : scene_(scene), visibility_(*model.visibility), doppler_(*model.doppler),
      lights_(model.lights), settings_(settings) {}

Vec3 PathIntegrator::viewerSideNormal(const ShadingPoint& p) {
    const Vec3& ns = p.geometry.ns;
    return dot(p.wo, ns) >= 0 ? ns : -ns;
}

double PathIntegrator::environmentDirectionPdf(double pick, const Vec3& wi, const Vec3& nSide) {
    return pick * std::max(0.0, dot(wi, nSide)) * kInvPi;
}

double PathIntegrator::skyPdf(double pick, const ShadingPoint& p, const Vec3& wi,
                              const FrameChange& leave) const {
    const Environment& sky = scene_.environment();
    if (!sky.isMap()) return environmentDirectionPdf(pick, wi, viewerSideNormal(p));
    // The map's world pdf in the shading frame: p_shading = p_world (ν_shading/ν_world)², the
    // inverse of the shading → world change's pdf factor.
    return pick * sky.pdf(leave.direction) / leave.pdfFactor();
}

WorldRay PathIntegrator::leaving(const PathVertex& v, const Vec3& worldLook,
                                 const FrameChange& incident) const {
    // Where the body is shaded in its BVH's frame (the exact model, or the world in both), the
    // shadow ray's direction there is the incident one the light sample has worked out.
    const Boost& bvh = visibility_.bvhFrame(v.hit.group);
    const bool same = &bvh == v.shading.frame || (bvh.isIdentity() && v.shading.frame->isIdentity());
    return visibility_.spawn(v.hit, worldLook,
                             same ? incident : visibility_.bvhLook(v.hit.group, worldLook));
}

PathSample PathIntegrator::trace(const CameraRay& cameraRay, SampledWavelengths& cameraLambda,
                                 const Sampler& sampler, SnapshotCoverage* coverage) const {
    const int n = cameraLambda.size();
    PathSample out{SampledSpectrum(n, 0.0), {}};
    SampledSpectrum& L = out.radiance;
    // The camera's frame change (physics.md 10.1), the identity for a camera at rest: the path
    // leaves the camera's frame as it leaves a body's, its throughput carrying L λ⁵ back.
    const FrameChange observed = doppler_.fromCamera(cameraRay);
    SampledSpectrum beta(n, observed.unshifted() ? 1.0 : observed.radianceFactor());
    SampledWavelengths lambda = inDestination(cameraLambda, observed);  // world λ of the segment
    WorldRay ray{cameraRay.origin, cameraRay.direction, -1, {}, 0, {}};
    PreviousVertex prev;
    double pathLength = 0;  // S, the world light path so far (snapshot acceptance)
    // One vertex record, rewritten at each bounce, and the light choices of this bounce and
    // the last (for the MIS weight of an emitter a bounce finds), alternating.
    PathVertex v;
    const RestFrameHit& h = v.hit;
    ShadingPoint& p = v.shading;
    LightSampler::AtReceiver receivers[2];

    for (int depth = 0;; ++depth) {
        ConeHit found;
        ++out.rays;
        if (!visibility_.intersect(ray, &found, std::numeric_limits<double>::infinity(),
                                   pathLength, depth == 0 ? coverage : nullptr)) {
            double w = prev.specular ? 1.0
                                     : settings_.lightSampling.ofBsdfSample(prev.pdf, prev.environmentPdf);
            L += beta * scene_.environment().radiance(ray.direction, lambda) * w;
            break;
        }
        pathLength += found.s;
        visibility_.restFrameHit(ray, found, pathLength, &v.hit);

        // Step 1: into the frame the body is shaded in, by the model's Doppler rule.
        doppler_.enter(h, lambda, beta, &p);
        const RestMesh& mesh = scene_.meshes()[h.mesh];
        const Material& mat = scene_.materialOf(mesh);
        // The camera's own look-back distance and Doppler factor: s_camera = s / ρ, and
        // ν_camera/ν_body = (ν_world/ν_body) / ρ.
        if (depth == 0)
            out.first = {true, h.s / cameraRay.rho, h.rest.ns, mesh.node, p.doppler / observed.rho,
                         h.event.t};

        // Step 4: emission of the body, at its own wavelengths.
        if (mat.isEmissive()) L += beta * emittedAtHit(v, prev);
        if (depth >= settings_.maxDepth) break;
        // The bounce's random numbers, drawn together (core/sampler.h).
        const Sampler::BounceSample u = sampler.bounce(depth);

        // Step 2: shade. Dispersion may leave the hero wavelength alone on the path.
        Bsdf bsdf = mat.bsdf(p.geometry, p.lambda, cameraLambda);
        if (p.lambda.secondaryTerminated()) p.received.terminateSecondary();

        // Step 5: next-event estimation. The light choice here also serves the sky's pdf and
        // the MIS weight of the emitter the bounce may hit; a delta lobe needs neither.
        const bool nee = !bsdf.isDelta();
        LightSampler::AtReceiver& here = receivers[depth & 1];
        if (nee) {
            lights_.at({h.event, p.frame}, &here);
            L += beta * sampleDirectLight(v, here, bsdf, u, out.rays) * p.reemission;
        }

        // Step 3: sample a direction and leave the body's frame. A delta lobe reflects the
        // arriving wavelengths, which differ from the body's own only under the paper's rule.
        auto bs = bsdf.sample(p.woLocal, u.lobe, u.direction.x, u.direction.y);
        if (bs && bs->delta && p.reemission != 1.0)
            bs = mat.bsdf(p.geometry, p.received, cameraLambda)
                     .sample(p.woLocal, u.lobe, u.direction.x, u.direction.y);
        if (!bs || bs->pdf <= 0 || bs->f.isBlack()) break;
        Vec3 wi = p.local.toWorld(bs->wi);
        beta *= bs->f * (std::abs(dot(wi, p.geometry.ns)) / bs->pdf);

        FrameChange leave = doppler_.leave(p, wi, bs->delta, lambda, beta);
        // Light must not leak through the surface where shading normals disagree with it: the
        // side is the geometry's, asked where the surface is (the BVH's frame).
        const FrameChange outBvh = visibility_.bvhLook(h.group, leave.direction);
        bool reflects = dot(outBvh.direction, h.ngBvh) * dot(h.toBvh.direction, h.ngBvh) < 0;
        if (reflects == bs->transmission) break;
        const int sky = scene_.environmentLightIndex();
        prev = {bs->delta, bs->pdf, leave.rho,
                bs->delta || sky < 0 ? 0.0
                                     : skyPdf(lights_.probability(size_t(sky), here), p, wi, leave),
                bs->delta ? nullptr : &here};
        ray = visibility_.spawn(h, leave.direction, outBvh);

        if (depth + 1 >= settings_.rouletteDepth) {
            double q = std::max(0.05, 1 - beta.maxValue());
            if (u.roulette < q) break;
            beta *= 1 / (1 - q);
        }
    }
    return out;
}

SampledSpectrum PathIntegrator::emittedAtHit(const PathVertex& v, const PreviousVertex& prev) const {
    const RestFrameHit& h = v.hit;
    const ShadingPoint& p = v.shading;
    const RestMesh& mesh = scene_.meshes()[h.mesh];
    const Material& mat = scene_.materialOf(mesh);
    if (!h.arrivedOnFront() && !mat.emitsFromBack()) return SampledSpectrum(p.lambda.size(), 0.0);
    SampledSpectrum Le = mat.emitted(h.rest.uv, p.lambda) * p.reemission;
    if (prev.specular || mesh.firstLight < 0) return Le;
    size_t light = size_t(mesh.firstLight + h.prim);
    double pick = lights_.probability(light, *prev.lights);
    if (pick == 0) return Le;  // a light the model cannot sample: found by BSDF sampling alone
    // The hit's light-sampling pdf: in the BVH's frame, where emitters are sampled (physics.md
    // 4.4 step 5), at distance σ = ρ s; then converted to the frame the direction was sampled in.
    const TriangleLight& tl = scene_.triangleLights()[scene_.lights()[light].index];
    double cosL = std::abs(dot(h.toBvh.direction, h.ngBvh));
    double sigma = h.s * h.toBvh.rho;
    double pdfEmitter = pick * sigma * sigma / (tl.area * cosL);
    // ν_prev/ν_emitter = 1 / (ν_world/ν_prev · ν_emitter/ν_world).
    FrameChange emitterToPrev{-h.look, 1.0 / (prev.rhoToWorld * h.toBvh.rho)};
    return Le * settings_.lightSampling.ofBsdfSample(prev.pdf, pdfEmitter * emitterToPrev.pdfFactor());
}

SampledSpectrum PathIntegrator::sampleDirectLight(const PathVertex& v,
                                                  const LightSampler::AtReceiver& here,
                                                  const Bsdf& bsdf,
                                                  const Sampler::BounceSample& u,
                                                  int& rays) const {
    const int n = v.shading.lambda.size();
    if (lights_.empty()) return SampledSpectrum(n, 0.0);
    const LightSampler::Choice choice = lights_.sample(u.lightChoice, here);
    const double pick = choice.probability;
    if (pick == 0) return SampledSpectrum(n, 0.0);
    const LightRef& ref = scene_.lights()[choice.light];
    // Under `bsdf` BSDF sampling finds every emitter and the sky, but no delta light.
    if (ref.type != LightType::Punctual && !settings_.lightSampling.samplesLights())
        return SampledSpectrum(n, 0.0);
    // Each light samples itself (core/lights.h); what differs here is how its light reaches
    // the shading frame: a delta irradiance (ρ³), an emitter's radiance through the Doppler
    // rule, the sky's radiance (ρ⁵), physics.md 4.3.
    switch (ref.type) {
    case LightType::Punctual:
        return directFromPunctual(v, scene_.punctualLights()[ref.index], bsdf, rays) * (1.0 / pick);
    case LightType::Triangle:
        return directFromTriangle(v, scene_.triangleLights()[ref.index], pick, bsdf,
                                  u.lightPosition, rays);
    case LightType::Environment:
        return directFromEnvironment(v, pick, bsdf, u.lightPosition, rays);
    }
    return SampledSpectrum(n, 0.0);
}

SampledSpectrum PathIntegrator::directFromPunctual(const PathVertex& v, const PunctualLight& light,
                                                   const Bsdf& bsdf, int& rays) const {
    const RestFrameHit& h = v.hit;
    const ShadingPoint& p = v.shading;
    SampledSpectrum zero(p.lambda.size(), 0.0);
    PunctualLight::Incidence in;
    if (!light.illuminate(h.event.x, &in)) return zero;
    // The lamp's photon seen in the shading frame: E(λ) = ρ³ E_world(ρ λ) (physics.md 4.3).
    FrameChange fc = p.incident(in.look);
    Vec3 wi = fc.direction;
    SampledSpectrum f = bsdf.f(p.woLocal, p.toLocal(wi)) * std::abs(dot(wi, p.geometry.ns));
    if (f.isBlack()) return zero;
    ++rays;
    if (visibility_.occluded(leaving(v, in.look, fc), in.distance * (1 - 1e-7), h.pathLength))
        return zero;
    SampledSpectrum E = light.spectrum().sample(inSource(p.lambda, fc)) *
                        (in.falloff * fc.receivedIrradianceFactor());
    return f * E;
}

SampledSpectrum PathIntegrator::directFromTriangle(const PathVertex& v, const TriangleLight& tl,
                                                   double pick, const Bsdf& bsdf,
                                                   const Vec2& u, int& rays) const {
    const RestFrameHit& h = v.hit;
    const ShadingPoint& p = v.shading;
    SampledSpectrum zero(p.lambda.size(), 0.0);
    const RestMesh& m = scene_.meshes()[tl.mesh];
    const Material& mat = scene_.materialOf(m);
    // Emitters are sampled in their rest frame, where they are static: a moving one only on
    // the light cone, whose BVH frame that is (LightSampler gives the others probability 0).
    const Boost& emitterFrame = scene_.groups()[m.group].boost();
    const TriangleLight::Point y = tl.sample(m, u);
    Vec3 x = m.group == h.group ? h.pBvh : emitterFrame.toRest(h.event).x;
    Vec3 toY = y.position - x;
    double dist2 = lengthSquared(toY);
    if (dist2 == 0) return zero;
    double dist = std::sqrt(dist2);
    Vec3 lookLight = toY / dist;  // look direction in the emitter's frame
    double cosY = -dot(lookLight, y.normal);
    if (cosY <= 0 && !mat.emitsFromBack()) return zero;
    cosY = std::abs(cosY);
    if (cosY == 0) return zero;

    // Emitter frame -> world -> shading frame; ρ multiplies to ν_shading/ν_emitter.
    FrameChange toWorld = emitterFrame.lookToWorld(lookLight);
    FrameChange incident = p.incident(toWorld.direction);
    Vec3 wi = incident.direction;
    const BsdfValue b = bsdf.evaluate(p.woLocal, p.toLocal(wi));
    SampledSpectrum f = b.f * std::abs(dot(wi, p.geometry.ns));
    if (f.isBlack()) return zero;
    // Visible when nothing lies between: an occlusion query from where the shadow ray starts
    // in the emitter's frame (the origin pushed off the receiver's surface in the shading
    // point's own group, the exact event in every other) to the triangle's plane, stopped
    // short of that plane by the surface offset, and converted to the world look-back distance
    // s = σ · ν_world/ν_emitter (physics.md 4.1, 4.4 step 5). The stop is measured across the
    // plane, not along the ray: the offset origin's ray meets the plane ε (n_x·n_y)/cos θ_y
    // from the sampled point, which at grazing incidence is far more than any fixed length
    // along the ray.
    WorldRay shadow = leaving(v, toWorld.direction, incident);
    Vec3 from = m.group == h.group ? shadow.originBvh : x;
    double stop = surfaceOffset(std::max(maxAbs(from), maxAbs(y.position) + m.triangleExtent(tl.prim)));
    double across = dot(lookLight, y.normal);  // cos θ_y, signed
    double sigmaMax = (dot(y.position - from, y.normal) - std::copysign(stop, across)) / across;
    if (sigmaMax <= 0) return zero;  // the receiver touches the plane: no segment to test
    ++rays;
    if (visibility_.occluded(shadow, sigmaMax * toWorld.rho, h.pathLength)) return zero;

    DopplerRule::Received r = doppler_.fromEmitter(p, m.group, toWorld, incident);
    SampledSpectrum Le = mat.emitted(y.uv, r.lambda) * r.factor;
    double lightPdf = pick * dist2 / (tl.area * cosY) * then(toWorld, incident).pdfFactor();
    return f * Le * (settings_.lightSampling.ofLightSample(lightPdf, b.pdf) / lightPdf);
}

SampledSpectrum PathIntegrator::directFromEnvironment(const PathVertex& v, double pick,
                                                      const Bsdf& bsdf, const Vec2& u,
                                                      int& rays) const {
    const ShadingPoint& p = v.shading;
    SampledSpectrum zero(p.lambda.size(), 0.0);
    const Environment& sky = scene_.environment();
    // A map is sampled by its luminance in the world, where it rests, and its pdf converted to
    // the shading frame with dΩ ν² (physics.md 4.3). A uniform sky is sampled cosine-weighted
    // about the normal on the viewer's side, in the shading frame: the pdf there is known
    // whatever the aberration of the sky.
    Vec3 wi;               // shading frame
    double lightPdf;       // shading frame
    FrameChange leave;     // wi into the world: the world look, ρ = ν_world/ν_shading
    FrameChange incident;  // that world look seen in the shading frame, for the shadow ray
    if (sky.isMap()) {
        const Environment::Sample s = sky.sample(u);
        if (s.pdf <= 0) return zero;
        incident = p.incident(s.look);
        wi = incident.direction;
        leave = {s.look, 1.0 / incident.rho};
        lightPdf = pick * s.pdf * incident.pdfFactor();
    } else {
        Vec3 nSide = viewerSideNormal(p);
        wi = Frame(nSide).toWorld(sampleCosineHemisphere(u.x, u.y));
        lightPdf = environmentDirectionPdf(pick, wi, nSide);
        leave = p.outgoing(wi);
    }
    if (lightPdf <= 0) return zero;
    const BsdfValue b = bsdf.evaluate(p.woLocal, p.toLocal(wi));
    SampledSpectrum f = b.f * std::abs(dot(wi, p.geometry.ns));
    if (f.isBlack()) return zero;
    ++rays;
    if (!sky.isMap()) incident = p.incident(leave.direction);
    if (visibility_.occluded(leaving(v, leave.direction, incident),
                             std::numeric_limits<double>::infinity(), v.hit.pathLength))
        return zero;
    // The world's sky seen from the shading frame: L λ⁵ invariant (physics.md 4.3).
    SampledSpectrum Lenv =
        sky.radiance(leave.direction, inDestination(p.lambda, leave)) * leave.radianceFactor();
    return f * Lenv * (settings_.lightSampling.ofLightSample(lightPdf, b.pdf) / lightPdf);
}

}  // namespace terrell
