// The glTF model's energy (physics.md 14): its directional albedo ∫ f cos θi dωi in a white
// furnace, by a quadrature of this file's own — three deterministic grids, one over the half
// vector shaped by a GGX density written out again here, one cosine-weighted, one dense at the
// horizon, combined by the balance heuristic — never by the BSDF's sampler or by the albedo
// table. Expected values are
// 1 where the material is lossless, Schlick's Fresnel or Lambert's albedo in the limits, the
// series Kulla and Conty sum in closed form, and the glow the specified form is known for.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/bsdf/bsdf.h"
#include "core/bsdf/ggx_albedo_quadrature.h"

using namespace terrell;

namespace {

SampledSpectrum flat(double v) { return SampledSpectrum(4, v); }

Vec3 dirFromDegrees(double theta) {
    const double t = theta * kPi / 180;
    return {std::sin(t), 0, std::cos(t)};
}

// GGX's D(wm) cos θm, a density of the half vector over its hemisphere (Walter et al. 2007).
double ggxHalfVectorDensity(double alpha, double cosM) {
    const double a2 = alpha * alpha, c2 = cosM * cosM, t = c2 * (a2 - 1) + 1;
    return a2 / (kPi * t * t) * cosM;
}

// ∫ g(wi) dωi over the upper hemisphere, for wo.z > 0 and a lobe of GGX's α: n × n midpoints of
// a grid over the half vector (tan²θm = α² u / (1 − u), φm = 2π v: D cos θm dωm = du dv),
// reflected; n × n of a cosine-weighted grid (cos θi = √u), which resolves a base around a
// narrow lobe; and n × n of a grid dense at the horizon (cos θi = u², density 1 / (4π √cos θi)),
// where a grazing view's lobe lies flat. Each point is weighted g / (N Σ p): the balance
// heuristic.
template <class G>
double hemisphere(const Vec3& wo, double alpha, int n, const G& g) {
    auto densities = [&](const Vec3& wi) {
        const Vec3 wm = normalize(wo + wi);
        const double pHalf = ggxHalfVectorDensity(alpha, wm.z) / (4 * dot(wo, wm));
        return pHalf + wi.z / kPi + 1 / (4 * kPi * std::sqrt(wi.z));
    };
    double sum = 0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double u = (i + 0.5) / n, v = (j + 0.5) / n, phi = 2 * kPi * v;
            // The half-vector grid.
            const double tan2 = alpha * alpha * u / (1 - u), cosM = 1 / std::sqrt(1 + tan2);
            const double sinM = std::sqrt(1 - cosM * cosM);
            const Vec3 wm(sinM * std::cos(phi), sinM * std::sin(phi), cosM);
            const Vec3 wi = wm * (2 * dot(wo, wm)) - wo;
            if (dot(wo, wm) > 0 && wi.z > 0) sum += g(wi) / densities(wi);
            // The cosine and the horizon grids.
            for (const double cosI : {std::sqrt(u), u * u}) {
                const double sinI = std::sqrt(1 - cosI * cosI);
                const Vec3 wc(sinI * std::cos(phi), sinI * std::sin(phi), cosI);
                sum += g(wc) / densities(wc);
            }
        }
    return sum / (double(n) * n);
}

double alphaOf(const GltfPbrBsdf& b) { return std::max(b.roughness * b.roughness, 1e-4); }

// The directional albedo ∫ f(wo, wi)[0] cos θi dωi.
double albedo(const GltfPbrBsdf& b, const Vec3& wo, int n = 160) {
    return hemisphere(wo, alphaOf(b), n, [&](const Vec3& wi) { return b.f(wo, wi)[0] * wi.z; });
}

GltfPbrBsdf material(double base, double metallic, double roughness, bool specified = false) {
    GltfPbrBsdf b{flat(base), metallic, roughness, 1.5, 0.0};
    if (specified) b.compensation = nullptr;
    return b;
}

const double kRoughness[] = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
const double kDegrees[] = {0, 20, 40, 60, 70, 80, 85, 89};

// The table's interpolation error, largest at grazing views of a nearly smooth lobe (physics.md
// 14.2), and the quadrature's own: 10⁻³ up to 80°, 3 · 10⁻³ beyond.
double tolerance(double degrees) { return degrees <= 80 ? 1e-3 : 3e-3; }

}  // namespace

// A white material loses nothing: the energy-conserving form reflects exactly what it receives
// at every roughness and angle — dielectric, metal, a blend, and a KHR_materials_specular
// dielectric (F0 tinted, F90 0.7) whose weaker Fresnel the coupled base makes up for.
TEST(GltfEnergy, WhiteFurnaceIsLosslessAtEveryRoughnessAndAngle) {
    struct Case {
        std::string name;
        GltfPbrBsdf b;
    };
    std::vector<Case> cases;
    for (double r : kRoughness) {
        cases.push_back({"dielectric", material(1, 0, r)});
        cases.push_back({"metal", material(1, 1, r)});
        cases.push_back({"metallic 0.4", material(1, 0.4, r)});
        GltfPbrBsdf s = material(1, 0, r);
        s.hasSpecular = true;
        s.specularF0 = flat(0.3);
        s.specularF90 = 0.7;
        cases.push_back({"specular", s});
    }
    for (const Case& c : cases)
        for (double deg : kDegrees) {
            const double a = albedo(c.b, dirFromDegrees(deg));
            EXPECT_NEAR(a, 1.0, tolerance(deg)) << c.name << " roughness " << c.b.roughness
                                                << " at " << deg << "°";
        }
}

// A lossy material never gains energy: grey dielectric, grey metal and a blend, at most 1 at
// every roughness and angle — and strictly less, for they absorb.
TEST(GltfEnergy, GreyFurnaceNeverGlows) {
    for (double r : kRoughness)
        for (double metallic : {0.0, 0.5, 1.0})
            for (double deg : kDegrees) {
                const double a = albedo(material(0.5, metallic, r), dirFromDegrees(deg));
                EXPECT_LE(a, 1.0 + tolerance(deg)) << r << " " << metallic << " " << deg;
                EXPECT_LT(a, 0.99) << r << " " << metallic << " " << deg;
            }
}

// Transmission takes its share off the top: the opaque part of a white material with
// transmission 0.3 reflects 0.7, the smooth glass lobe the rest (its R + T = 1, by hand in
// Bsdf.DielectricWeightsByHand).
TEST(GltfEnergy, TransmissionLeavesTheOpaquePartItsShare) {
    for (double r : {0.0, 0.5, 1.0})
        for (double deg : {0.0, 60.0, 85.0}) {
            GltfPbrBsdf b = material(1, 0, r);
            b.transmission = 0.3;
            EXPECT_NEAR(albedo(b, dirFromDegrees(deg)), 0.7, tolerance(deg)) << r << " " << deg;
        }
}

// Mirror-like limit: a smooth metal reflects Schlick's F(μo) = F0 + (1 − F0)(1 − μo)⁵, in
// either form (the multiply scattered energy vanishes with the roughness).
TEST(GltfEnergy, SmoothMetalReflectsSchlicksFresnel) {
    for (bool specified : {false, true})
        for (double base : {0.2, 0.9})
            for (double deg : {0.0, 40.0, 70.0, 80.0}) {
                const double mu = std::cos(deg * kPi / 180);
                const double F = base + (1 - base) * std::pow(1 - mu, 5);
                EXPECT_NEAR(albedo(material(base, 1, 0, specified), dirFromDegrees(deg)), F, 1e-3)
                    << specified << " " << base << " " << deg;
            }
}

// A smooth dielectric over a grey base, energy-conserving: F(μo) goes to the mirror and the
// base receives the rest, F(μo) + base (1 − F(μo)), F Schlick's with F0 = 0.04 (IOR 1.5).
TEST(GltfEnergy, SmoothDielectricSharesWithItsBase) {
    for (double base : {0.0, 0.5})
        for (double deg : {0.0, 40.0, 70.0, 80.0}) {
            const double mu = std::cos(deg * kPi / 180);
            const double F = 0.04 + 0.96 * std::pow(1 - mu, 5);
            EXPECT_NEAR(albedo(material(base, 0, 0), dirFromDegrees(deg)), F + base * (1 - F), 1e-3)
                << base << " " << deg;
        }
}

// Lambert-like limit: with KHR_materials_specular's specular = 0 (F0 = F90 = 0) a dielectric is
// Lambert's base/π, pointwise, in either form and at any roughness.
TEST(GltfEnergy, NoSpecularIsLambert) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0, 1);
    for (bool specified : {false, true})
        for (double r : {0.0, 0.5, 1.0}) {
            GltfPbrBsdf b = material(0.6, 0, r, specified);
            b.hasSpecular = true;
            b.specularF0 = flat(0);
            b.specularF90 = 0;
            for (int k = 0; k < 200; ++k) {
                const double z = u(rng), s = std::sqrt(1 - z * z), phi = 2 * kPi * u(rng);
                const Vec3 wo = dirFromDegrees(90 * u(rng)), wi(s * std::cos(phi), s * std::sin(phi), z);
                EXPECT_NEAR(b.f(wo, wi)[0], 0.6 / kPi, 1e-7) << specified << " " << r;
            }
            EXPECT_NEAR(albedo(b, dirFromDegrees(50)), 0.6, 1e-3);
        }
}

// The form as specified, kept: a white rough dielectric reflects about 1.11 of what it
// receives at grazing views (README; the base weighted by 1 − F at the half vector) and 1.00
// head-on, and a white metal only the single-scattering albedo, less than 1 when rough.
TEST(GltfEnergy, SpecifiedFormGlowsAndDarkensAsItIsKnownTo) {
    const double head = albedo(material(1, 0, 0.5, true), dirFromDegrees(0));
    const double grazing = albedo(material(1, 0, 0.5, true), dirFromDegrees(85));
    EXPECT_NEAR(head, 1.0, 0.01);
    EXPECT_GT(grazing, 1.08);
    EXPECT_LT(grazing, 1.14);
    EXPECT_LT(albedo(material(1, 1, 1.0, true), dirFromDegrees(0)), 0.35);
}

// Reciprocity: f(wo, wi) = f(wi, wo) in both forms (Kulla–Conty's lobe and the coupled base
// are symmetric products; the single lobe is), to float's rounding.
TEST(GltfEnergy, BothFormsAreReciprocal) {
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> u(0, 1);
    auto upper = [&] {
        const double z = u(rng), s = std::sqrt(1 - z * z), phi = 2 * kPi * u(rng);
        return Vec3(s * std::cos(phi), s * std::sin(phi), z);
    };
    for (bool specified : {false, true})
        for (double r : {0.1, 0.5, 1.0})
            for (double metallic : {0.0, 0.4, 1.0}) {
                const GltfPbrBsdf b = material(0.7, metallic, r, specified);
                for (int k = 0; k < 500; ++k) {
                    const Vec3 a = upper(), c = upper();
                    const double fa = b.f(a, c)[0], fc = b.f(c, a)[0];
                    EXPECT_NEAR(fa, fc, 2e-6 * std::max(fa, 1.0)) << specified << " " << r;
                }
            }
}

// The sampling density integrates to at most 1 over the hemisphere (what the specular lobe's
// reflections send below the horizon is lost, never more), in both forms: it is a density.
TEST(GltfEnergy, PdfIntegratesToAtMostOne) {
    for (bool specified : {false, true})
        for (double r : {0.0, 0.3, 1.0})
            for (double metallic : {0.0, 1.0})
                for (double deg : {0.0, 60.0, 85.0}) {
                    const GltfPbrBsdf b = material(0.7, metallic, r, specified);
                    const Vec3 wo = dirFromDegrees(deg);
                    const double total =
                        hemisphere(wo, alphaOf(b), 160, [&](const Vec3& wi) { return b.pdf(wo, wi); });
                    EXPECT_LE(total, 1 + 1e-3) << specified << " " << r << " " << metallic << " " << deg;
                    EXPECT_GT(total, 0.5) << specified << " " << r << " " << metallic << " " << deg;
                }
}

// Schlick's hemispherical average 2∫ F μ dμ = F0 + (F90 − F0)/21, against a midpoint sum.
TEST(GltfEnergy, SchlickAverageByQuadrature) {
    for (double f0 : {0.0, 0.04, 0.5})
        for (double f90 : {0.0, 0.7, 1.0}) {
            double sum = 0;
            const int n = 100000;
            for (int k = 0; k < n; ++k) {
                const double mu = (k + 0.5) / n;
                sum += 2 * (f0 + (f90 - f0) * std::pow(1 - mu, 5)) * mu / n;
            }
            EXPECT_NEAR(schlickAverage(f0, f90), sum, 1e-9);
        }
}

// Kulla and Conty's colour is the series of bounces k ≥ 2, F^k E (1 − E)^(k−1), over its value
// at F = 1, summed term by term; 1 for a white Fresnel.
TEST(GltfEnergy, MultipleScatteringFresnelIsTheSeriesOfBounces) {
    for (double F : {0.04, 0.5, 0.95, 1.0})
        for (double E : {0.3, 0.7, 0.99}) {
            double series = 0, white = 0;
            for (int k = 2; k < 4000; ++k) {
                series += std::pow(F, k) * E * std::pow(1 - E, k - 1);
                white += E * std::pow(1 - E, k - 1);
            }
            EXPECT_NEAR(multipleScatteringFresnel(F, E), series / white, 1e-12) << F << " " << E;
        }
    EXPECT_DOUBLE_EQ(multipleScatteringFresnel(1.0, 0.4), 1.0);
}

// The table against this file's quadrature of the single lobe alone (the form as specified,
// white metal: F = 1, albedo E(μo)), and against two closed forms. At α = 1 head-on, D = 1/π,
// Λ(wi) = (1/cos 2θm − 1)/2 so G2 = cos 2θm / cos²θm, and E = ∫₀^{π/4} 2 cos 2θ tan θ dθ =
// 1 − ln 2. At roughness 0 the half vector is the normal: the Schlick split averages to
// 2∫ (1 − (1 − μ)⁵) μ dμ = 20/21 and 1/21.
TEST(GltfEnergy, AlbedoTableIsTheSingleLobesAlbedo) {
    const GgxAlbedoTable& t = GgxAlbedoTable::get();
    for (double r : {0.05, 0.25, 0.5, 0.77, 1.0})
        for (double deg : {0.0, 30.0, 60.0, 75.0, 85.0}) {
            const double e = albedo(material(1, 1, r, true), dirFromDegrees(deg));
            EXPECT_NEAR(t.slice(r).at(std::cos(deg * kPi / 180)).e(), e, tolerance(deg))
                << r << " " << deg;
        }
    EXPECT_NEAR(t.slice(1).at(1).e(), 1 - std::log(2.0), 1e-5);
    EXPECT_NEAR(t.slice(0).average().a, 20.0 / 21, 1e-4);
    EXPECT_NEAR(t.slice(0).average().b, 1.0 / 21, 1e-4);
}

// The table compiled into the library is what the quadrature gives on this machine, bit for bit
// (the build wrote it in hexadecimal, apps/ggx_albedo_table.cpp): no stale or rounded table.
TEST(GltfEnergy, CompiledTableIsTheQuadratureBitForBit) {
    const GgxAlbedoNodes q = ggxAlbedoByQuadrature();
    const GgxAlbedoTable& t = GgxAlbedoTable::get();
    constexpr int kMu = GgxAlbedoTable::kMu, kRoughness = GgxAlbedoTable::kRoughness;
    ASSERT_EQ(q.nodes.size(), size_t(kMu * kRoughness));
    ASSERT_EQ(q.averages.size(), size_t(kRoughness));
    for (int i = 0; i < kRoughness; ++i) {
        EXPECT_EQ(t.average(i).a, q.averages[i].a) << i;
        EXPECT_EQ(t.average(i).b, q.averages[i].b) << i;
        for (int j = 0; j < kMu; ++j) {
            ASSERT_EQ(t.node(i, j).a, q.nodes[i * kMu + j].a) << i << " " << j;
            ASSERT_EQ(t.node(i, j).b, q.nodes[i * kMu + j].b) << i << " " << j;
        }
    }
}

// A grey metal's furnace against its parts, each found another way: the single lobe as
// specified (this file's quadrature, F0 = base, F90 = 1) plus the multiply scattered energy the
// white single lobe loses, 1 − E(μo) by the same quadrature, coloured by Kulla and Conty's F_ms
// of the metal's own average Fresnel F̄ = base + (1 − base)/21 (physics.md 14.3). A white metal
// or a dielectric with base 1 cannot tell a wrong F_ms: F_ms(1) = 1 whatever its form, and the
// dielectric's cancels against its coupled base. F_ms(base) instead of F_ms(F̄) is off here by
// 0.002 to 0.012 (tried: 9 of the 9 cases fail).
TEST(GltfEnergy, GreyMetalsMultipleScatteringHasItsAverageFresnelsColour) {
    const double base = 0.5;
    for (double r : {0.5, 0.8, 1.0})
        for (double deg : {0.0, 40.0, 70.0}) {
            const Vec3 wo = dirFromDegrees(deg);
            const double single = albedo(material(base, 1, r, true), wo);
            const double lost = 1 - albedo(material(1, 1, r, true), wo);
            const double eAvg = GgxAlbedoTable::get().slice(r).average().e();
            const double fAvg = base + (1 - base) / 21;
            const double expected = single + fAvg * fAvg * eAvg / (1 - fAvg * (1 - eAvg)) * lost;
            EXPECT_NEAR(albedo(material(base, 1, r), wo), expected, tolerance(deg)) << r << " " << deg;
        }
}

// A dielectric whose specular layer reflects everything (KHR_materials_specular F0 = F90 = 1,
// as an IOR of 1e300 gives): the base receives nothing, its normalisation 1 − Ē_s is 0 and
// guarded, and the furnace reads 1 from the specular lobes alone, finite everywhere.
TEST(GltfEnergy, ASpecularLayerThatReflectsEverythingLeavesTheBaseNothing) {
    for (double r : {0.0, 0.3, 1.0}) {
        GltfPbrBsdf b = material(0.8, 0, r);
        b.hasSpecular = true;
        b.specularF0 = flat(1);
        b.specularF90 = 1;
        for (double deg : {0.0, 60.0, 85.0}) {
            const Vec3 wo = dirFromDegrees(deg);
            for (double di : {0.0, 45.0, 80.0}) {
                const Vec3 wi(-std::sin(di * kPi / 180), 0, std::cos(di * kPi / 180));
                EXPECT_TRUE(std::isfinite(b.f(wo, wi)[0])) << r << " " << deg << " " << di;
            }
            EXPECT_NEAR(albedo(b, wo), 1.0, tolerance(deg)) << r << " " << deg;
        }
    }
}
