// Scenes built in code for the renderer tests, so each expected value can be derived by hand
// from a geometry the test states exactly.
#pragma once
#include <cmath>
#include <vector>

#include "core/camera.h"
#include "core/film.h"
#include "core/renderer.h"
#include "core/scene.h"

namespace terrell::test {

inline MeshDesc uvSphere(Vec3 centre, double radius, int segments, int rings, bool smoothNormals,
                         int material = 0) {
    MeshDesc m;
    m.material = material;
    m.pivot = centre;
    for (int r = 0; r <= rings; ++r) {
        double theta = kPi * r / rings;
        for (int s = 0; s <= segments; ++s) {
            double phi = 2 * kPi * s / segments;
            Vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
            Vec3 p = centre + n * radius;
            m.positions.insert(m.positions.end(), {float(p.x), float(p.y), float(p.z)});
            if (smoothNormals) m.normals.insert(m.normals.end(), {float(n.x), float(n.y), float(n.z)});
        }
    }
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            uint32_t a = r * (segments + 1) + s, b = a + segments + 1;
            // Counter-clockwise seen from outside: normals by winding point outwards.
            if (r != 0) m.indices.insert(m.indices.end(), {a, a + 1, b});
            if (r != rings - 1) m.indices.insert(m.indices.end(), {a + 1, b + 1, b});
        }
    return m;
}

// Axis-aligned rectangle in the plane z = z0, [x0,x1]×[y0,y1], facing +z or -z.
inline MeshDesc rectangleZ(double x0, double x1, double y0, double y1, double z0, bool faceUp,
                           int material) {
    MeshDesc m;
    m.material = material;
    m.positions = {float(x0), float(y0), float(z0), float(x1), float(y0), float(z0),
                   float(x1), float(y1), float(z0), float(x0), float(y1), float(z0)};
    if (faceUp) m.indices = {0, 1, 2, 0, 2, 3};
    else m.indices = {0, 2, 1, 0, 3, 2};
    return m;
}

inline CameraDesc lookAt(Vec3 position, Vec3 target, Vec3 up, double yfov) {
    CameraDesc c;
    c.name = "test";
    c.position = position;
    c.forward = normalize(target - position);
    c.right = normalize(cross(c.forward, up));
    c.up = cross(c.right, c.forward);
    c.yfov = yfov;
    return c;
}

inline MaterialDesc constantMaterial(BsdfKind kind, double reflectance) {
    MaterialDesc m;
    m.bsdf = kind;
    m.hasSpectralReflectance = true;
    m.reflectance = Spectrum::constant(reflectance);
    return m;
}

struct Rendered {
    std::vector<float> xyz, alpha;
    int width = 0, height = 0;
    double Y(int x, int y) const { return xyz[3 * (size_t(y) * width + x) + 1]; }
    // The mean of Y over the image.
    double meanY() const {
        double m = 0;
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) m += Y(x, y) / (width * height);
        return m;
    }
};

// The camera events of rays starting at `camera` at time t.
inline ViewRange viewAt(const Vec3& camera, double t = 0) { return {camera, 0, t, t}; }

inline Rendered renderScene(SceneDesc desc, const CameraDesc& cam, int w, int h,
                            const RenderSettings& settings,
                            const ModelSettings& modelSettings = {}) {
    Scene scene(std::move(desc));
    Camera camera(cam, w, h, 0.0);
    Model model(scene, modelSettings, viewOf(camera));
    AovSet aovs;
    aovs.alpha = true;
    Film film(w, h, aovs);
    render(scene, model, camera, settings, film);
    return {film.xyz(), film.alpha(), w, h};
}

inline Rendered renderScene(SceneDesc desc, const CameraDesc& cam, int w, int h, int spp,
                            int maxDepth = 8, uint64_t seed = 1, bool lightSampling = true,
                            const ModelSettings& modelSettings = {}) {
    RenderSettings s;
    s.spp = spp;
    s.seed = seed;
    s.integrator.maxDepth = maxDepth;
    s.integrator.lightSampling = LightSampling::named("lightSampling", lightSampling ? "mis" : "bsdf");
    return renderScene(std::move(desc), cam, w, h, s, modelSettings);
}

}  // namespace terrell::test

namespace terrell::test {

// Radiance along one camera ray at chosen wavelengths (camera frame), for deterministic paths
// (delta lobes, emitters seen directly, point lights).
inline std::vector<double> traceRay(const Scene& scene, const Event& origin, const Vec3& dir,
                                    const std::vector<double>& lambdas, int maxDepth = 8,
                                    FirstHit* first = nullptr,
                                    const ModelSettings& modelSettings = {}) {
    IntegratorSettings s;
    s.maxDepth = maxDepth;
    Model model(scene, modelSettings, viewAt(origin.x, origin.t));
    PathIntegrator integrator(scene, model, s);
    SamplerKeys keys(0);
    Sampler sampler(keys, 0, 0, 0);
    std::vector<double> out(lambdas.size());
    for (size_t i = 0; i < lambdas.size(); ++i) {
        // One wavelength at a time: sampleUniform(0, 1, lo, hi) is exactly lo.
        SampledWavelengths one = SampledWavelengths::sampleUniform(0.0, 1, lambdas[i], lambdas[i] + 1);
        PathSample ps = integrator.trace({origin, dir}, one, sampler);
        out[i] = ps.radiance[0];
        if (first) *first = ps.first;
    }
    return out;
}

// Planck's law, unnormalised, λ in nm (the test's own oracle).
inline double planck(double lambdaNm, double kelvin) {
    const double h = 6.62607015e-34, c = 299792458.0, k = 1.380649e-23;
    double l = lambdaNm * 1e-9;
    return 2 * h * c * c / std::pow(l, 5) / std::expm1(h * c / (l * k * kelvin));
}

// A large Lambertian plane z = 0 moving with β (in its own plane when β_z = 0) under a static
// point light of constant intensity.
inline SceneDesc planeUnderPointLight(const Vec3& beta, double albedo, double intensity,
                                      const Vec3& light) {
    SceneDesc d;
    d.materials.push_back(constantMaterial(BsdfKind::Lambert, albedo));
    MeshDesc plane = rectangleZ(-500, 500, -500, 500, 0, true, 0);
    plane.velocity = beta;
    d.meshes.push_back(plane);
    LightDesc l;
    l.position = light;
    l.spectrum = Spectrum::constant(intensity);
    d.lights.push_back(l);
    return d;
}

inline MaterialDesc emitterMaterial(const Spectrum& emission) {
    MaterialDesc m = constantMaterial(BsdfKind::Lambert, 0.0);
    m.hasSpectralEmission = true;
    m.emission = emission;
    return m;
}

}  // namespace terrell::test
