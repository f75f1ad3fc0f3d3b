#include "core/scene_desc.h"

#include "core/lorentz.h"

namespace terrell {

void moveBody(MeshDesc& m, const Vec3& pivot) {
    const Vec3 by = pivot - m.pivot;
    for (size_t k = 0; k + 2 < m.positions.size(); k += 3)
        for (int c = 0; c < 3; ++c) m.positions[k + c] = float(m.positions[k + c] + by[c]);
    m.pivot = pivot;
}

CameraDesc CameraDesc::atTime(double t) const {
    if (!worldLine) return *this;
    CameraDesc c = *this;
    const WorldLinePiece& p = worldLine->at(t);
    c.worldLine.reset();
    c.velocity = p.beta;
    // Riding the body: its offset from the pivot is a rest-frame offset, contracted along β.
    const double b2 = dot(p.beta, p.beta);
    const Vec3 along = b2 > 0 ? p.beta * (dot(offset, p.beta) / b2) : Vec3();
    c.position = p.pivotAtZero + (offset - along) + (b2 > 0 ? along / Boost(p.beta).gamma() : along);
    return c;
}

void expandWorldLines(SceneDesc& scene) {
    std::vector<MeshDesc> out;
    for (MeshDesc& m : scene.meshes) {
        if (!m.worldLine) {
            out.push_back(std::move(m));
            continue;
        }
        const std::shared_ptr<const WorldLine> line = m.worldLine;
        m.worldLine.reset();
        for (const WorldLinePiece& p : line->pieces()) {
            MeshDesc piece = m;
            moveBody(piece, p.pivotAtZero);
            piece.velocity = p.beta;
            piece.windowBegin = p.begin;
            piece.windowEnd = p.end;
            out.push_back(std::move(piece));
        }
    }
    scene.meshes = std::move(out);
}

void resolveApparentAnchors(SceneDesc& scene, CameraDesc& cameraDesc, double cameraTime) {
    if (cameraDesc.anchor == Anchor::Apparent) {
        cameraDesc.position = cameraDesc.position - cameraDesc.velocity * cameraTime;
        cameraDesc.anchor = Anchor::T0;
    }
    const Vec3 camera = cameraDesc.positionAt(cameraTime);
    for (MeshDesc& m : scene.meshes) {
        if (m.anchor != Anchor::Apparent) continue;
        m.anchor = Anchor::T0;
        if (lengthSquared(m.velocity) == 0) continue;
        moveBody(m, pivotSeenAt(m.pivot, m.velocity, camera, cameraTime));
    }
}

void setCameraVelocity(CameraDesc& camera, const Vec3& beta) {
    camera.velocity = beta;
    camera.position = camera.translation;
}

bool MaterialDesc::isEmissive() const {
    if (hasSpectralEmission) return !emission.isBlack();
    return emissiveStrength > 0 &&
           (emissiveFactor[0] > 0 || emissiveFactor[1] > 0 || emissiveFactor[2] > 0);
}

}  // namespace terrell
