#include "apps/job/scene_setup.h"

#include <cmath>
#include <cstdio>

#include "util/error.h"

namespace terrell {

CameraDesc chooseCamera(const SceneDesc& scene, const std::string& name, bool quiet) {
    std::string wanted = name.empty() ? scene.defaultCamera : name;
    if (!wanted.empty()) {
        for (const auto& c : scene.cameras)
            if (c.name == wanted) return c;
        std::string known;
        for (const auto& c : scene.cameras) known += (known.empty() ? "" : ", ") + c.name;
        throw InputError(scene.path + ": --camera: '" + wanted + "': no such camera (cameras: " +
                         (known.empty() ? "none" : known) + ")");
    }
    if (!scene.cameras.empty()) return scene.cameras.front();
    // No camera in the file: look at the bounds from +z, 45° vertical field of view.
    Vec3 lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300);
    for (const auto& m : scene.meshes)
        for (size_t k = 0; k + 2 < m.positions.size(); k += 3)
            for (int c = 0; c < 3; ++c) {
                lo[c] = std::min(lo[c], double(m.positions[k + c]));
                hi[c] = std::max(hi[c], double(m.positions[k + c]));
            }
    CameraDesc cam;
    cam.name = "auto";
    cam.yfov = kPi / 4;
    Vec3 center = scene.meshes.empty() ? Vec3() : (lo + hi) * 0.5;
    double radius = scene.meshes.empty() ? 1.0 : std::max(1e-3, 0.5 * length(hi - lo));
    cam.position = cam.translation = center + Vec3(0, 0, radius / std::sin(cam.yfov / 2));
    if (!quiet) std::fprintf(stderr, "terrell: note: %s has no camera; framing the scene from +z\n",
                             scene.path.c_str());
    return cam;
}

void resolveResolution(const CameraDesc& camera, int* width, int* height) {
    // glTF: a perspective camera may state its aspect ratio; an orthographic one states its
    // half extents, whose ratio is its aspect.
    double aspect = !camera.perspective ? camera.xmag / camera.ymag
                    : camera.aspectRatio > 0 ? camera.aspectRatio
                                             : 4.0 / 3.0;
    if (*width <= 0 && *height <= 0) *width = 640;
    if (*width <= 0) *width = std::max(1, int(std::lround(*height * aspect)));
    if (*height <= 0) *height = std::max(1, int(std::lround(*width / aspect)));
}

}  // namespace terrell
