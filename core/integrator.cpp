#include "core/integrator.h"

#include <cmath>

#include "core/sfarti2009.h"

namespace terrell {

namespace {
// λ in the destination frame of a frame change; identity frames keep the exact values.
SampledWavelengths across(const SampledWavelengths& l, const FrameChange& fc) {
    return fc.rho == 1.0 ? l : l.scaled(fc.lambdaScale());
}
void scaleRadiance(SampledSpectrum& s, const FrameChange& fc) {
    if (fc.rho != 1.0) s *= fc.radianceFactor();
}
}  // namespace

PathIntegrator::PathIntegrator(const Scene& scene, const IntegratorSettings& settings,
                               double cameraTime)
    : scene_(scene), settings_(settings), query_(scene, settings.model, cameraTime),
      eps_(rayEpsilon(scene)) {}

Vec3 PathIntegrator::viewerSideNormal(const RestFrameHit& h) {
    const Vec3& ns = h.geometry.ns;
    return dot(h.wo, ns) >= 0 ? ns : -ns;
}

double PathIntegrator::environmentDirectionPdf(const Vec3& wi, const Vec3& nSide) const {
    int i = scene_.environmentLightIndex();
    if (i < 0) return 0.0;
    return scene_.lightProbability(size_t(i)) * std::max(0.0, dot(wi, nSide)) * kInvPi;
}

SampledSpectrum PathIntegrator::environmentRadiance(const SampledWavelengths& l) const {
    if (!scene_.hasEnvironment()) return SampledSpectrum(l.size(), 0.0);
    return scene_.environment().sample(l);
}

PathSample PathIntegrator::trace(const CameraRay& cameraRay, SampledWavelengths& cameraLambda,
                                 Sampler& sampler, SnapshotCoverage* coverage) const {
    const int n = cameraLambda.size();
    PathSample out{SampledSpectrum(n, 0.0), {}};
    SampledSpectrum& L = out.radiance;
    SampledSpectrum beta(n, 1.0);
    SampledWavelengths lambda = cameraLambda;  // world-frame λ of the current segment
    WorldRay ray{cameraRay.origin, cameraRay.direction, -1, {}, 0};
    PreviousVertex prev;
    double pathLength = 0;  // S, the world light path so far (snapshot acceptance)

    for (int depth = 0;; ++depth) {
        ConeHit hit;
        out.rays += int(scene_.groups().size());
        if (!query_.intersect(ray, &hit, std::numeric_limits<double>::infinity(), pathLength,
                              depth == 0 ? coverage : nullptr)) {
            double w = prev.specular || !settings_.lightSampling
                           ? 1.0
                           : powerHeuristic(prev.pdf, prev.environmentPdf);
            L += beta * environmentRadiance(lambda) * w;
            break;
        }
        pathLength += hit.s;

        // Step 1: into the frame the body is shaded in, by the model's Doppler rule.
        RestFrameHit h = makeRestFrameHit(scene_, ray, hit, shadesInRestFrame(hit.group),
                                          settings_.model.doppler == DopplerModel::Paper);
        h.pathLength = pathLength;
        SurfaceShift shift = enterSurface(h, lambda, beta);
        const RestMesh& mesh = scene_.meshes()[h.mesh];
        const Material& mat = scene_.materialOf(mesh);
        if (depth == 0) out.first = {true, h.s, h.geometry.ns, mesh.node, shift.doppler, h.event.t};

        // Step 4: emission of the body, at its own wavelengths.
        if (mat.isEmissive()) L += beta * emittedAtHit(h, shift.lambda, prev) * shift.factor;
        if (depth >= settings_.maxDepth) break;

        // Step 2: shade.
        Bsdf bsdf = mat.bsdf(h.geometry, shift.lambda, cameraLambda);
        if (shift.lambda.secondaryTerminated() && !lambda.secondaryTerminated())
            lambda.terminateSecondary();
        Frame frame(h.geometry.ns);
        Vec3 woLocal = frame.toLocal(h.wo);

        // Step 5: next-event estimation.
        if (settings_.lightSampling && !bsdf.isDelta())
            L += beta * sampleDirectLight(h, bsdf, frame, shift.lambda, sampler, out.rays) *
                 shift.factor;

        // Step 3: sample a direction and leave the body's frame.
        double uc = sampler.get1D(), u1 = sampler.get1D(), u2 = sampler.get1D();
        auto bs = bsdf.sample(woLocal, uc, u1, u2);
        if (!bs || bs->pdf <= 0 || bs->f.isBlack()) break;
        Vec3 wi = frame.toWorld(bs->wi);
        beta *= bs->f * (std::abs(dot(wi, h.geometry.ns)) / bs->pdf);
        // Light must not leak through the geometric surface where shading normals disagree.
        bool reflects = dot(wi, h.geometry.ng) * dot(h.wo, h.geometry.ng) > 0;
        if (reflects == bs->transmission) break;

        FrameChange leave = leaveSurface(h, wi, bs->delta, shift, lambda, beta);
        prev = {bs->delta, bs->pdf, leave.rho,
                bs->delta ? 0.0 : environmentDirectionPdf(wi, viewerSideNormal(h))};
        ray = h.spawn(leave.direction, wi, eps_);

        if (depth + 1 >= settings_.rouletteDepth) {
            double q = std::max(0.05, 1 - beta.maxValue());
            if (sampler.get1D() < q) break;
            beta *= 1 / (1 - q);
        }
    }
    return out;
}

bool PathIntegrator::shadesInRestFrame(int group) const {
    return settings_.model.doppler == DopplerModel::Exact &&
           !scene_.groups()[group].boost().isIdentity();
}

const Boost& PathIntegrator::shadingBoost(const RestFrameHit& h) const {
    static const Boost identity;
    return shadesInRestFrame(h.group) ? scene_.groups()[h.group].boost() : identity;
}

PathIntegrator::SurfaceShift PathIntegrator::enterSurface(const RestFrameHit& h,
                                                         const SampledWavelengths& lambda,
                                                         SampledSpectrum& beta) const {
    const Boost& body = scene_.groups()[h.group].boost();
    if (body.isIdentity() || settings_.model.doppler == DopplerModel::None) return {lambda, 1.0, 1.0};
    if (settings_.model.doppler == DopplerModel::Exact) {
        // physics.md 4.4 step 1: λ_rest = λ/ρ, radiance × ρ⁻⁵; everything after is rest-frame.
        scaleRadiance(beta, h.entered);
        return {across(lambda, h.entered), 1.0, 1.0 / h.entered.rho};
    }
    // The paper (physics.md 5): the body re-emits towards the receiver what it receives,
    // unshifted in its own frame: λ_object = D_p λ_received, radiance × D_p.
    double Dp = sfarti2009::dopplerFactorPaper(body.beta(), h.wo);
    return {lambda.scaled(Dp), Dp, Dp};
}

FrameChange PathIntegrator::leaveSurface(const RestFrameHit& h, const Vec3& wi, bool delta,
                                         const SurfaceShift& shift, SampledWavelengths& lambda,
                                         SampledSpectrum& beta) const {
    if (shadesInRestFrame(h.group)) {
        // physics.md 4.4 step 3: λ_world = λ_rest / b, radiance × b⁻⁵.
        FrameChange leave = scene_.groups()[h.group].boost().lookToWorld(wi);
        lambda = across(shift.lambda, leave);
        scaleRadiance(beta, leave);
        return leave;
    }
    // Paper: a specular bounce passes the light on unshifted (3.3, 4.2); a diffuse one is the
    // body re-emitting at its own wavelengths with the headlight factor D_p (3.6, 4.1).
    if (!delta && shift.factor != 1.0) {
        lambda = shift.lambda;
        beta *= shift.factor;
    }
    return {wi, 1.0};
}

SampledSpectrum PathIntegrator::emittedAtHit(const RestFrameHit& h,
                                             const SampledWavelengths& restLambda,
                                             const PreviousVertex& prev) const {
    const RestMesh& mesh = scene_.meshes()[h.mesh];
    const Material& mat = scene_.materialOf(mesh);
    if (dot(h.wo, h.geometry.ng) <= 0 && !mat.emitsFromBack())
        return SampledSpectrum(restLambda.size(), 0.0);
    SampledSpectrum Le = mat.emitted(h.geometry.uv, restLambda);
    // Emitters outside the light list (moving ones under non-exact geometry) are found by
    // BSDF sampling alone.
    if (prev.specular || !settings_.lightSampling || mesh.firstLight < 0) return Le;
    // The hit's light-sampling pdf, in the frame the direction was sampled in.
    double cosL = std::abs(dot(h.wo, h.geometry.ng));
    const TriangleLight& tl = scene_.triangleLights()[scene_.lights()[mesh.firstLight + h.prim].index];
    double pick = scene_.lightProbability(size_t(mesh.firstLight + h.prim));
    double dist = h.s * h.entered.rho;  // rest-frame distance σ = ρ s
    double pdfRest = pick * dist * dist / (tl.area * cosL);
    // ν_prev/ν_rest = 1/(ν_world/ν_prev · ν_rest/ν_world); p_prev = p_rest (ν_prev/ν_rest)².
    double r = 1.0 / (prev.rhoToWorld * h.entered.rho);
    double lightPdf = pdfRest * r * r;
    return Le * powerHeuristic(prev.pdf, lightPdf);
}

SampledSpectrum PathIntegrator::sampleDirectLight(const RestFrameHit& h, const Bsdf& bsdf,
                                                  const Frame& frame,
                                                  const SampledWavelengths& restLambda,
                                                  Sampler& sampler, int& rays) const {
    const Distribution1D& dist = scene_.lightDistribution();
    double u = sampler.get1D();
    if (dist.empty()) return SampledSpectrum(restLambda.size(), 0.0);
    size_t i = dist.sample(u);
    double pick = dist.probability(i);
    const LightRef& ref = scene_.lights()[i];
    switch (ref.type) {
    case LightType::Punctual:
        return directFromPunctual(h, scene_.punctualLights()[ref.index], bsdf, frame, restLambda,
                                  rays) *
               (1.0 / pick);
    case LightType::Triangle:
        return directFromTriangle(h, scene_.triangleLights()[ref.index], pick, bsdf, frame,
                                  restLambda, sampler, rays);
    case LightType::Environment:
        return directFromEnvironment(h, bsdf, frame, restLambda, sampler, rays);
    }
    return SampledSpectrum(restLambda.size(), 0.0);
}

SampledSpectrum PathIntegrator::directFromPunctual(const RestFrameHit& h, const LightDesc& light,
                                                   const Bsdf& bsdf, const Frame& frame,
                                                   const SampledWavelengths& restLambda,
                                                   int& rays) const {
    const int n = restLambda.size();
    SampledSpectrum zero(n, 0.0);
    Vec3 dWorld;
    double sMax = std::numeric_limits<double>::infinity(), invDist2 = 1.0, spot = 1.0;
    if (light.kind == LightKind::Directional) {
        dWorld = -light.direction;
    } else {
        Vec3 toLight = light.position - h.event.x;
        double d2 = lengthSquared(toLight);
        if (d2 == 0) return zero;
        sMax = std::sqrt(d2);
        dWorld = toLight / sMax;
        invDist2 = 1 / d2;
        spot = spotAttenuation(light, -dWorld);
        if (light.range > 0 && sMax > light.range) return zero;
    }
    if (spot == 0) return zero;
    // The incident photon seen in the rest frame (physics.md 4.3): E_rest(λ) = ρ³ E_world(ρ λ).
    FrameChange fc = shadingBoost(h).lookToRest(dWorld);
    Vec3 wi = fc.direction;
    SampledSpectrum f = bsdf.f(frame.toLocal(h.wo), frame.toLocal(wi)) *
                        std::abs(dot(wi, h.geometry.ns));
    if (f.isBlack()) return zero;
    rays += int(scene_.groups().size());
    if (query_.occluded(h.spawn(dWorld, wi, eps_), sMax * (1 - 1e-7), h.pathLength)) return zero;
    SampledWavelengths worldLambda = fc.rho == 1.0 ? restLambda : restLambda.scaled(fc.rho);
    SampledSpectrum E = light.spectrum.sample(worldLambda) * (invDist2 * spot);
    if (fc.rho != 1.0) E *= fc.rho * fc.rho * fc.rho;
    return f * E;
}

SampledSpectrum PathIntegrator::directFromTriangle(const RestFrameHit& h, const TriangleLight& tl,
                                                   double pick, const Bsdf& bsdf,
                                                   const Frame& frame,
                                                   const SampledWavelengths& restLambda,
                                                   Sampler& sampler, int& rays) const {
    const int n = restLambda.size();
    SampledSpectrum zero(n, 0.0);
    double u1 = sampler.get1D(), u2 = sampler.get1D();
    const RestMesh& m = scene_.meshes()[tl.mesh];
    const Material& mat = scene_.materialOf(m);
    const VelocityGroup& lightGroup = scene_.groups()[m.group];
    uint32_t i0 = m.indices[3 * tl.prim], i1 = m.indices[3 * tl.prim + 1],
             i2 = m.indices[3 * tl.prim + 2];
    // Uniform point on the triangle, in the emitter's rest frame where it is static.
    double su = std::sqrt(u1), b0 = 1 - su, b1 = u2 * su, b2 = 1 - b0 - b1;
    Vec3 y = m.vertex(i0) * b0 + m.vertex(i1) * b1 + m.vertex(i2) * b2;
    Vec3 ny = triangleNormal(m, tl.prim);
    Vec3 x = m.group == h.group ? h.p : lightGroup.boost().toRest(h.event).x;
    Vec3 toY = y - x;
    double dist2 = lengthSquared(toY);
    if (dist2 == 0) return zero;
    double dist = std::sqrt(dist2);
    Vec3 lookLight = toY / dist;  // look direction in the emitter's frame
    double cosY = -dot(lookLight, ny);
    if (cosY <= 0 && !mat.emitsFromBack()) return zero;
    cosY = std::abs(cosY);
    if (cosY == 0) return zero;

    // Emitter frame -> world -> shading frame; ρ multiplies to ν_shading/ν_emitter.
    FrameChange toWorld = lightGroup.boost().lookToWorld(lookLight);
    FrameChange toShading = then(toWorld, shadingBoost(h).lookToRest(toWorld.direction));
    Vec3 wi = toShading.direction;
    SampledSpectrum f = bsdf.f(frame.toLocal(h.wo), frame.toLocal(wi)) *
                        std::abs(dot(wi, h.geometry.ns));
    if (f.isBlack()) return zero;
    double sMax = dist * toWorld.rho;  // world look-back distance s = σ · ν_world/ν_emitter
    rays += int(scene_.groups().size());
    // Visible when the first surface along the ray is the sampled triangle itself (or lies at
    // its distance): exact in every frame, unlike shortening the ray by a margin that the
    // origin offset and the frame changes would have to be converted into.
    ConeHit blocker;
    if (query_.intersect(h.spawn(toWorld.direction, wi, eps_), &blocker, sMax * (1 + 1e-3),
                         h.pathLength) &&
        !(blocker.mesh == tl.mesh && blocker.prim == tl.prim) && blocker.s < sMax * (1 - 1e-3))
        return zero;

    Vec2 uv;
    if (!m.uvs.empty())
        uv = {m.uvs[2 * i0] * b0 + m.uvs[2 * i1] * b1 + m.uvs[2 * i2] * b2,
              m.uvs[2 * i0 + 1] * b0 + m.uvs[2 * i1 + 1] * b1 + m.uvs[2 * i2 + 1] * b2};
    double r = toShading.rho;  // ν_shading / ν_emitter
    SampledSpectrum Le = mat.emitted(uv, r == 1.0 ? restLambda : restLambda.scaled(r));
    if (r != 1.0) Le *= std::pow(r, 5);  // L λ⁵ invariant (physics.md 4.3)
    double lightPdf = pick * dist2 / (tl.area * cosY) * r * r;
    double bsdfPdf = bsdf.pdf(frame.toLocal(h.wo), frame.toLocal(wi));
    return f * Le * (powerHeuristic(lightPdf, bsdfPdf) / lightPdf);
}

SampledSpectrum PathIntegrator::directFromEnvironment(const RestFrameHit& h, const Bsdf& bsdf,
                                                      const Frame& frame,
                                                      const SampledWavelengths& restLambda,
                                                      Sampler& sampler, int& rays) const {
    SampledSpectrum zero(restLambda.size(), 0.0);
    double u1 = sampler.get1D(), u2 = sampler.get1D();
    // Cosine-weighted about the normal on the viewer's side, in the shading (rest) frame:
    // the pdf there is known whatever the aberration of the sky.
    Vec3 nSide = viewerSideNormal(h);
    Vec3 wi = Frame(nSide).toWorld(sampleCosineHemisphere(u1, u2));
    double lightPdf = environmentDirectionPdf(wi, nSide);
    if (lightPdf <= 0) return zero;
    SampledSpectrum f = bsdf.f(frame.toLocal(h.wo), frame.toLocal(wi)) *
                        std::abs(dot(wi, h.geometry.ns));
    if (f.isBlack()) return zero;
    FrameChange leave = shadingBoost(h).lookToWorld(wi);
    rays += int(scene_.groups().size());
    if (query_.occluded(h.spawn(leave.direction, wi, eps_), std::numeric_limits<double>::infinity(), h.pathLength))
        return zero;
    SampledSpectrum Lenv = environmentRadiance(across(restLambda, leave));
    scaleRadiance(Lenv, leave);
    double bsdfPdf = bsdf.pdf(frame.toLocal(h.wo), frame.toLocal(wi));
    return f * Lenv * (powerHeuristic(lightPdf, bsdfPdf) / lightPdf);
}

}  // namespace terrell
