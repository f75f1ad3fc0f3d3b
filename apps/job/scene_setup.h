// What render, bench, study and the Python module share: choosing the camera and the image
// size for a loaded scene.
#pragma once
#include <string>

#include "core/scene_desc.h"

namespace terrell {

// --camera NAME, else the scene's default camera, else the first camera, else a camera that
// frames the scene's bounds from +z (said in a note on stderr unless quiet).
CameraDesc chooseCamera(const SceneDesc& scene, const std::string& name, bool quiet);

// Missing width/height follow the camera's aspect ratio (a perspective camera's aspectRatio,
// an orthographic camera's xmag/ymag, else 4:3; default 640 wide).
void resolveResolution(const CameraDesc& camera, int* width, int* height);

}  // namespace terrell
