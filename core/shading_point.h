// A surface hit as its Doppler rule (core/doppler_rule.h) shades it: the frame the body is
// shaded in, the arriving ray and wavelengths there, and the shading geometry in that frame.
#pragma once
#include "core/lorentz.h"
#include "core/material.h"

namespace terrell {

struct ShadingPoint {
    const Boost* frame = nullptr;  // world -> the frame the body is shaded in
    FrameChange fromWorld;         // the arriving ray there: look direction, ρ = ν_shading/ν_world
    Vec3 wo;                       // towards the previous vertex, shading frame
    ShadingGeometry geometry;      // normals in the shading frame
    Frame local;                   // about geometry.ns: the BSDF's coordinates
    Vec3 woLocal;                  // wo in them
    SampledWavelengths received;   // the arriving wavelengths in the shading frame
    // The body's own wavelengths — its emission, its non-delta lobes and the light they receive
    // — and the factor on all of those: received × D_p and D_p under the paper, else received, 1.
    // A delta lobe reflects `received`.
    SampledWavelengths lambda;
    double reemission = 1;
    double doppler = 1;            // D = ν_arriving, world / ν_body (the doppler AOV)

    // A world look direction seen in the shading frame (ρ = ν_shading/ν_world), and a shading-
    // frame look direction in the world (ρ = ν_world/ν_shading).
    FrameChange incident(const Vec3& worldLook) const { return frame->lookToRest(worldLook); }
    FrameChange outgoing(const Vec3& look) const { return frame->lookToWorld(look); }
    // A shading-frame direction in the BSDF's coordinates.
    Vec3 toLocal(const Vec3& w) const { return local.toLocal(w); }
};

}  // namespace terrell
