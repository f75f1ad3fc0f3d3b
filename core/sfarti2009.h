// The seed paper's prescription (A. Sfarti, "The correct representation of objects moving at
// relativistic speeds", 2009), equation by equation, as docs/physics.md section 5 makes it
// precise. This is the `sfarti2009`
// model: it is implemented faithfully, *including where it is wrong*; physics.md section 6
// lists where it parts from exact special relativity (core/lorentz.h, the `lorentz` model).
//
// Conventions (physics.md 1): c = 1, the world frame is the camera frame (the paper's S'; a
// moving camera is refused under this model, physics.md 10.5),
// β is the velocity of the object relative to the camera, |β| < 1. Scalar `beta` arguments are
// the paper's V/c, a speed in [0, 1). γ and γ−1 come from terrell::Boost (stable, physics.md 3).
// At β = 0 every function returns its input unchanged, bit for bit.
#pragma once
#include "core/vecmath.h"

namespace terrell::sfarti2009 {

// ---- Section 2: geometry of normals and reflection -----------------------------------------

// (2.5) N' = N⊥ + N∥/γ (N∥ the component of N along β̂), normalised with (2.6); used for
// shading in the world frame (physics.md 5 "Normals"). n is expected to be unit (any non-zero
// length is normalised correctly). At β = 0 returns n unchanged, exactly.
// Wrong in exact SR (physics.md 6): the normal of the contracted body is the covector
// N⊥ + γ N∥; (2.5) transforms the normal like a position offset.
Vec3 normal(const Vec3& n, const Vec3& beta);

// (2.6) N'·N' = N² − β² N∥², which is 1 − β² N∥² for unit N: the squared length of the
// unnormalised (2.5) vector. Evaluated as N⊥² + N∥²/γ² (the same quantity without the
// cancellation of 1 − β² as |β| → 1). At β = 0 returns N·N.
double normalLengthSquared(const Vec3& n, const Vec3& beta);

// (2.7) R' = I' − 2 N'(N'·I'): the ideal mirror law (θ₂' = θ₁'). incident points towards the
// surface (the ray's direction of travel), the result points away; both unit, normal unit.
// Either orientation of the normal gives the same R'. The paper prints both forms with I' and N'
// swapped ("R' = N' + 2I' cos θ = N' − 2I'(N'·I')"): that is a unit vector too but not the
// reflected ray (it is N' mirrored about the plane perpendicular to I'). We implement the law
// the paper's text states, not the typo.
Vec3 reflect(const Vec3& incident, const Vec3& normal);

// ---- Section 3: Doppler shifts (frequencies; c = 1, beta = V/c scalar speed) --------------
// cosPhi is the paper's cos φ'. The stated ranges are the paper's; the formulas are evaluated
// as printed for any cosPhi (no clamping).

// (3.1) Mirror receding from the light source: f_mirror = f0 √(1−β²) / (1 + β cos φ'),
// φ' ∈ [0, π/2]. A red shift (f_mirror ≤ f0).
double mirrorReceding(double f0, double beta, double cosPhi);
// (3.2) Mirror approaching the camera: f_S' = f_mirror (1 + β cos φ') / √(1−β²).
double mirrorToCamera(double fMirror, double beta, double cosPhi);
// (3.4) Mirror approaching the light source (and receding from the camera):
// f_mirror = f0 √(1−β²) / (1 − β cos φ'), φ' ∈ [π/2, π]. The paper calls this a blue shift,
// but on its own range cos φ' ≤ 0 so 1 − β cos φ' ≥ 1 and f_mirror ≤ f0/γ: as printed it is a
// red shift (it equals (3.1) at π − φ'). Implemented as printed.
double mirrorApproaching(double f0, double beta, double cosPhi);
// (3.5) Mirror receding from the camera: f_S' = f_mirror (1 − β cos φ') / √(1−β²)
// (called a red shift in the paper; on φ' ∈ [π/2, π] it is ≥ γ f_mirror, a blue shift).
double mirrorToCameraReceding(double fMirror, double beta, double cosPhi);
// (3.3), and the same conclusion from (3.4)·(3.5): a specular bounce does not shift the
// frequency, f_S' = f0, for every φ' ∈ [0, π] (physics.md 5 "Specular bounce"). Returns f0
// exactly. Wrong in exact SR unless β lies in the mirror's plane (physics.md 6).
double specularFrequency(double f0);

// (3.6) Diffuse body approaching the camera: f_o = f_object (1 + β cos φ') / √(1−β²).
double diffuseApproaching(double fObject, double beta, double cosPhi);
// (3.7) Diffuse body receding from the camera: f_o = f_object (1 − β cos φ') / √(1−β²).
// (3.7) at φ' is (3.6) at π − φ': physics.md 5 merges both into dopplerFactorPaper.
double diffuseReceding(double fObject, double beta, double cosPhi);
// (3.8) φ' = π/2: f_o = f_object / √(1−β²) = γ f_object, a blue shift as the paper states.
// Exact SR in the camera frame gives the red shift f_object/γ at 90° (physics.md 4.2, 6).
double diffuseTransverse(double fObject, double beta);

// physics.md 5 "Doppler factor": (3.6)/(3.7) as one formula, D_p = f_o / f_object
// = γ (1 + β cos ψ), ψ the world-frame angle between β and towardsReceiver, the direction from
// the surface point to the receiver of that bounce (normalised here; must be non-zero).
// D_p > 1 is a blue shift. (3.8) follows: D_p = γ at ψ = 90°. Exact SR has the same formula
// with ψ measured in the body's rest frame; in the world frame it is 1/(γ(1 − β cos ψ)), see
// terrell::dopplerFactor (the two agree at ψ = 0 and ψ = π only). Returns 1 at β = 0 exactly.
double dopplerFactorPaper(const Vec3& beta, const Vec3& towardsReceiver);

// ---- Section 4: the headlight effect ------------------------------------------------------

// (4.1) Diffuse (emitting) body: E_S' = E_mirror (1 + β cos φ) / √(1−β²), the same single
// factor as (3.6) (physics.md 5 "Diffuse bounce": radiance × D_p, one power; exact SR has D⁵
// per unit wavelength, physics.md 6). The paper writes φ here, φ' in section 3: same angle.
double headlightEnergy(double eMirror, double beta, double cosPhi);
// (4.2) Specular surface: E_S' = E_mirror (no headlight effect). Returns eMirror exactly.
double specularEnergy(double eMirror);

// ---- Sections 2 and 3: snapshot fusion (physics.md 5 "Geometry") --------------------------
// The paper's snapshots t'_0 + kδ and its test |Σ|Δx'_i|/c − t'_k| < ε are read as look-back
// slices: slice j shows the moving groups at world time t_j = t_c − j δ, and a hit whose
// cumulative light path length from the camera is S belongs to slice j when |S − j δ| < ε.
// Across slices the nearest accepted hit wins (the paper's "fuse" of slices k and k−1).

// t_j = t_c − j δ.
double sliceTime(double cameraTime, int j, double delta);

// |S − j δ| < ε, strict. ε < δ/2 leaves holes ("missing whole parts"), larger ε blurs.
bool acceptSlice(double pathLength, int j, double delta, double epsilon);

// The look-back distances s of a ray whose path before it has length S that slice j can
// accept: |S + s − j δ| < ε, i.e. s in (lo, hi) = (jδ − S − ε, jδ − S + ε). The renderer
// queries slice j on this window and accepts a hit there by acceptSlice(S + s, ...).
struct SliceWindow {
    double lo, hi;
};
SliceWindow sliceWindow(double pathLength, int j, double delta, double epsilon);

// Number of slices j = 0 .. n−1 so that the last one reaches the largest light-travel
// (look-back) distance L of the scene: n = ceil(L/δ) + 1, i.e. (n−1) δ ≥ L; n = 1 for L ≤ 0.
// Limited to max(cap, 1); *capped (if given) tells whether the limit was hit. δ ≤ 0, a
// non-finite L or δ count as needing unboundedly many slices (capped).
int sliceCount(double sceneExtentLookback, double delta, int cap, bool* capped = nullptr);

// Lorentz contraction by 1/γ along β̂ of a rest-frame point about the pivot:
// pivot + r⊥ + r∥/γ with r = restPosition − pivot (physics.md 5: "moving groups are placed,
// Lorentz-contracted about their pivot, at slice times"). The world-simultaneous shape at t = 0.
// Offsets perpendicular to β are unchanged. At β = 0 returns restPosition exactly.
Vec3 contractAboutPivot(const Vec3& restPosition, const Vec3& pivot, const Vec3& beta);

// contracted + β t: the contracted point carried along the pivot's world line p0 + β t
// (physics.md 2) to world time t (e.g. a slice time t_j).
Vec3 placeAtTime(const Vec3& contracted, const Vec3& beta, double t);

}  // namespace terrell::sfarti2009
