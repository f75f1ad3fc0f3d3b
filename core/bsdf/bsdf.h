// A BSDF at one rest-frame hit: one of the lobe models of scene-format.md, chosen per material.
#pragma once
#include <variant>

#include "core/bsdf/dielectric.h"
#include "core/bsdf/gltf_pbr.h"
#include "core/bsdf/lambert.h"
#include "core/bsdf/mirror.h"

namespace terrell {

class Bsdf {
public:
    template <class Lobe>
    explicit Bsdf(Lobe lobe) : lobe_(std::move(lobe)) {}

    SampledSpectrum f(const Vec3& wo, const Vec3& wi) const {
        return std::visit([&](const auto& l) { return l.f(wo, wi); }, lobe_);
    }
    double pdf(const Vec3& wo, const Vec3& wi) const {
        return std::visit([&](const auto& l) { return l.pdf(wo, wi); }, lobe_);
    }
    // f(wo, wi) and pdf(wo, wi) together, the same values, for less than either alone costs
    // twice (for the glTF model: the half vector, D, Λ and the Fresnel weight once).
    BsdfValue evaluate(const Vec3& wo, const Vec3& wi) const {
        return std::visit([&](const auto& l) { return l.evaluate(wo, wi); }, lobe_);
    }
    // uc picks a lobe, (u1, u2) the direction. A non-delta sample's f and pdf are evaluate()'s
    // at its direction.
    std::optional<BsdfSample> sample(const Vec3& wo, double uc, double u1, double u2) const {
        return std::visit([&](const auto& l) { return l.sample(wo, uc, u1, u2); }, lobe_);
    }
    // True when f() is zero everywhere (only delta lobes): next-event estimation is useless.
    bool isDelta() const {
        return std::holds_alternative<MirrorBsdf>(lobe_) ||
               std::holds_alternative<DielectricBsdf>(lobe_) ||
               (std::holds_alternative<GltfPbrBsdf>(lobe_) &&
                std::get<GltfPbrBsdf>(lobe_).transmission >= 1);
    }

private:
    std::variant<LambertBsdf, MirrorBsdf, DielectricBsdf, GltfPbrBsdf> lobe_;
};

}  // namespace terrell
