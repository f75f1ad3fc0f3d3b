// terrell study stability: where methods fail. Five probes, each a sweep of one quantity to
// and past its breaking point, recording per point the non-finite samples, the snapshot holes
// and smear, the share of spectral lookups outside their data, the energy against a limit
// that must hold, the colour difference against a render that must agree, and the time:
//   speed   the scene's moving bodies at |β| from 0 to 0.9999, each kept where the camera sees
//           it (core/lorentz.h pivotSeenAt); energy and ΔE against |β| = 0 (continuity);
//   window  snapshot fusion with ε/δ from far too small to far too large; ΔE against the
//           exact geometry, holes and smear;
//   offset  the whole scene and camera moved 10 m … 10⁷ m from the world origin (float BVHs);
//           ΔE against no offset;
//   grazing a mirror receding along its normal at 0.5 c, and one moving in its own plane (which
//           must reflect unshifted), seen from 0° to 89.99° incidence under a blackbody sky
//           (built in); energy against the mirror at rest;
//   shift   a CIE D65 emitter (tabulated 300–830 nm) approaching or receding at Doppler
//           factors 0.1 … 10 (built in); energy against D⁵ ∫ D65(Dλ) ȳ(λ) dλ / ∫ ȳ.
#include <cmath>
#include <cstdio>
#include <functional>

#include "apps/cli/study/study.h"
#include "core/motion_tolerance.h"
#include "core/scene.h"
#include "spectral/cie.h"

namespace terrell::cli::study {

namespace {

struct Row {
    std::string probe, parameter;
    double value, seconds, nonfinite, holes, smear, outside, energy, deMean;  // shares, not %
};

void translate(SceneDesc& d, const Vec3& by) {
    for (MeshDesc& m : d.meshes) {
        for (size_t k = 0; k + 2 < m.positions.size(); k += 3)
            for (int c = 0; c < 3; ++c) m.positions[k + c] = float(m.positions[k + c] + by[c]);
        m.pivot += by;
    }
    for (LightDesc& l : d.lights) l.position += by;
    for (CameraDesc& c : d.cameras) c.position += by;
}

// Every moving body at speed v along its own direction, placed so that the camera sees its
// pivot where it sees it now.
void setSpeeds(SceneDesc& d, double v, const Vec3& camera, double tc) {
    for (MeshDesc& m : d.meshes) {
        double speed = length(m.velocity);
        if (speed == 0) continue;
        Vec3 q = apparentPosition(m.pivot, m.velocity, camera, tc);
        Vec3 beta = m.velocity * (v / speed);
        moveBody(m, pivotSeenAt(q, beta, camera, tc));
        m.velocity = beta;
    }
}

// A large rectangle z = 0 facing +z (material 0), moving with β.
MeshDesc plane(double z, const Vec3& beta, bool faceUp) {
    MeshDesc m;
    m.material = 0;
    const float h = 1e4f, zf = float(z);
    m.positions = {-h, -h, zf, h, -h, zf, h, h, zf, -h, h, zf};
    m.indices = faceUp ? std::vector<uint32_t>{0, 1, 2, 0, 2, 3} : std::vector<uint32_t>{0, 2, 1, 0, 3, 2};
    m.pivot = Vec3(0, 0, z);
    m.velocity = beta;
    m.nodeName = "probe";
    return m;
}

CameraDesc probeCamera(const Vec3& position, const Vec3& look) {
    CameraDesc c;
    c.name = "probe";
    c.position = position;
    c.forward = normalize(look);
    Vec3 up = std::abs(c.forward.y) < 0.9 ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
    c.right = normalize(cross(c.forward, up));
    c.up = cross(c.right, c.forward);
    c.yfov = 0.02;
    return c;
}

}  // namespace

int stability(const std::vector<std::string>& argv) {
    CommonOptions o;
    int spp = 16;
    Args a(argv);
    while (!a.done()) {
        std::string arg = a.next();
        if (parseCommon(a, arg, o)) continue;
        if (arg == "--spp") spp = parseInt(arg, a.value(arg), 1, 1 << 16);
        else throw InputError(arg + ": unknown option (see 'terrell help study')");
    }
    Study study(o, "stability");
    const double pixels = double(study.width()) * study.height();
    std::vector<Row> rows;
    auto record = [&](const std::string& probe, const std::string& parameter, double value,
                      const RunResult& r, double energy, double de) {
        rows.push_back({probe, parameter, value, r.stats.seconds, double(r.stats.nonFiniteSamples),
                        r.stats.lostPixels / pixels, r.stats.smearedPixels / pixels, r.outsideShare(),
                        energy, de});
    };
    Run exact;
    exact.spp = spp;

    // speed
    const SceneDesc& authored = study.desc();
    bool moving = false;
    for (const MeshDesc& m : authored.meshes) moving = moving || lengthSquared(m.velocity) > 0;
    ExrImage atRestImage;
    double atRestY = 0;
    std::vector<std::string> restNotes;
    if (moving) {
        for (double v : {0.0, 1e-9, 1e-6, 1e-4, 1e-3, 0.01, 0.1, 0.5, 0.9, 0.99, 0.999, 0.9999}) {
            SceneDesc d = authored;
            setSpeeds(d, v, study.camera().positionAt(o.time), o.time);
            RunResult r = study.render(Scene(d), exact);
            if (v == 0) {
                atRestImage = r.image;
                atRestY = r.meanY();
            }
            record("speed", "|beta|", v, r, atRestY > 0 ? r.meanY() / atRestY : std::nan(""),
                   metric(study.score(atRestImage, r.image), "de2000.mean"));
            // What the renderer's default tolerance would do with this speed.
            SceneDesc probe = d;
            ViewRange view{study.camera().positionAt(o.time), 0, o.time, o.time};
            if (v > 0 && !applyMotionTolerance(probe, view, 1e-4).velocities.empty())
                restNotes.push_back(cell(v));
        }
    } else {
        std::fprintf(stderr, "terrell study: note: nothing in %s moves; no speed or window probe\n",
                     o.scene.c_str());
    }

    // window
    if (moving) {
        Scene scene(authored);
        RunResult reference = study.render(scene, exact);
        const Camera camera(study.camera(), study.width(), study.height(), o.time);
        const double delta = Model(scene, ModelSettings::named("sfarti2009"), viewOf(camera))
                                 .visibility->snapshots()->sliceDt;
        for (double f : {1.0 / 16, 1.0 / 8, 1.0 / 4, 1.0 / 2, 1.0, 2.0, 4.0}) {
            Run run = exact;
            run.model.geometry = GeometryModel::Snapshot;
            run.model.sliceDt = delta;
            run.model.epsilon = f * delta;
            RunResult r = study.render(scene, run);
            record("window", "epsilon/delta", f, r, r.meanY() / reference.meanY(),
                   metric(study.score(reference.image, r.image), "de2000.mean"));
        }
    }

    // offset
    {
        ExrImage origin;
        double originY = 0;
        for (double d : {0.0, 1e1, 1e3, 1e5, 1e7}) {
            SceneDesc moved = authored;
            translate(moved, Vec3(d, 0.5 * d, 0));
            CameraDesc cam = study.camera();
            cam.position += Vec3(d, 0.5 * d, 0);
            RunResult r = study.render(Scene(moved), exact, cam, study.width(), study.height(), o.time);
            if (d == 0) {
                origin = r.image;
                originY = r.meanY();
            }
            record("offset", "offset (m)", d, r, originY > 0 ? r.meanY() / originY : std::nan(""),
                   metric(study.score(origin, r.image), "de2000.mean"));
        }
    }

    // grazing and shift: scenes of their own, one pixel's worth of directions each.
    // A mirror receding along its normal is met by every backward ray (one approaching at β is
    // out of reach beyond cos θ < β); one moving in its own plane must reflect unshifted.
    Run probeRun = exact;
    probeRun.spp = 16 * spp;
    auto renderProbe = [&](SceneDesc d, const CameraDesc& cam) {
        return study.render(Scene(std::move(d)), probeRun, cam, 8, 8, 0.0);
    };
    for (double deg : {0.0, 30.0, 60.0, 80.0, 89.0, 89.9, 89.99}) {
        double th = deg * kPi / 180;
        auto mirror = [&](const Vec3& beta) {
            SceneDesc d;
            MaterialDesc m;
            m.bsdf = BsdfKind::Mirror;
            m.hasSpectralReflectance = true;
            m.reflectance = Spectrum::constant(1.0);
            d.materials.push_back(m);
            d.meshes.push_back(plane(0, beta, true));
            d.hasEnvironment = true;
            d.environment = Spectrum::blackbody(5500);
            return renderProbe(d, probeCamera(Vec3(0, 0, 1), Vec3(std::sin(th), 0, -std::cos(th))));
        };
        RunResult still = mirror(Vec3());
        RunResult receding = mirror(Vec3(0, 0, -0.5)), inPlane = mirror(Vec3(0.5, 0, 0));
        record("grazing", "incidence (deg)", deg, receding, receding.meanY() / still.meanY(), std::nan(""));
        record("in-plane mirror", "incidence (deg)", deg, inPlane, inPlane.meanY() / still.meanY(),
               std::nan(""));
    }
    const Spectrum d65 = Spectrum::cieIlluminant("D65");
    for (double D : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0}) {
        double b = (D * D - 1) / (D * D + 1);
        SceneDesc d;
        MaterialDesc m;
        m.bsdf = BsdfKind::Lambert;
        m.hasSpectralReflectance = true;
        m.reflectance = Spectrum::constant(0.0);
        m.hasSpectralEmission = true;
        m.emission = Spectrum::cieIlluminant("D65");
        d.materials.push_back(m);
        d.meshes.push_back(plane(-5, Vec3(0, 0, b), true));
        RunResult r = renderProbe(d, probeCamera(Vec3(), Vec3(0, 0, -1)));
        // The emitter seen at D: L(λ) = D⁵ D65(Dλ) (physics.md 4.3), its Y by a 1 nm sum.
        double num = 0, den = 0;
        for (int nm = int(kLambdaMin); nm <= int(kLambdaMax); ++nm) {
            num += std::pow(D, 5) * d65(D * nm) * cie::yBar(nm);
            den += cie::yBar(nm);
        }
        double expected = num / den, measured = r.meanY();
        // Shifted wholly off the table, both are zero: the limit holds.
        double ratio = expected > 0 ? measured / expected : measured == 0 ? 1.0 : INFINITY;
        record("shift", "doppler factor", D, r, ratio, std::nan(""));
    }

    std::vector<std::vector<std::string>> cells;
    for (const Row& r : rows)
        cells.push_back({r.probe, r.parameter, cell(r.value), cell(r.seconds), cell(r.nonfinite),
                         cell(r.holes), cell(r.smear), cell(r.outside), cell(r.energy), cell(r.deMean)});
    study.writeCsv("results.csv",
                   {"probe", "parameter", "value", "seconds", "nonfinite", "holes", "smear",
                    "outside_share", "energy_ratio", "de2000_mean"},
                   cells);
    std::printf("stability: %s, %d x %d, %d spp\n\n", o.scene.c_str(), study.width(), study.height(), spp);
    std::printf("  %-8s %-16s %10s %9s %9s %7s %7s %9s %9s %9s\n", "probe", "parameter", "value",
                "seconds", "nonfinite", "holes%", "smear%", "outside%", "energy", "ΔE mean");
    for (const Row& r : rows)
        std::printf("  %-8s %-16s %10.5g %9.4f %9.0f %7.2f %7.2f %9.2f %9.5f %9.4f\n", r.probe.c_str(),
                    r.parameter.c_str(), r.value, r.seconds, r.nonfinite, 100 * r.holes, 100 * r.smear,
                    100 * r.outside, r.energy, r.deMean);
    if (moving) {
        std::string list;
        for (const auto& v : restNotes) list += (list.empty() ? "" : ", ") + v;
        std::printf("\nthe renderer's --tolerance 1e-4 renders at rest the speeds: %s\n",
                    list.empty() ? "none" : list.c_str());
    }
    std::printf("\nwrote %s\n", study.path("results.csv").c_str());
    std::fflush(stdout);
    study.chart("stability", "results.csv", o.scene);
    if (o.chart) std::printf("wrote %s and %s\n", study.path("chart.png").c_str(), study.path("chart.svg").c_str());
    return 0;
}

}  // namespace terrell::cli::study
