// terrell.Scene: a glTF scene read and parsed once, whose velocities can be changed between
// renders without reading any file again. It keeps the SceneDesc as authored (the job resolves
// apparent anchors and the motion tolerance on a copy of its own, apps/job/render_job.h), the
// node tree the velocities are derived from (io/scene_nodes.h), and the BVHs of its last render
// (core/bvh_pool.h), so that a β sweep rebuilds only the groups whose motion changed.
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/bvh_pool.h"
#include "core/scene_desc.h"
#include "io/scene_nodes.h"

namespace terrell::python {

class Scene {
public:
    Scene(const std::string& path, bool allowExternalFiles);

    const std::string& path() const { return desc_.path; }
    const LoadOptions& loadOptions() const { return load_; }
    // The name of every node of the file by glTF index ("" for an unnamed one): the names
    // set_velocity accepts, the indices the object AOV holds.
    const std::vector<std::string>& nodes() const { return nodes_.names; }
    // The velocity of each node that holds a mesh, as the next render sees it.
    std::map<std::string, Vec3> velocities() const;
    std::vector<std::string> cameras() const;
    const std::vector<std::string>& warnings() const { return desc_.warnings; }

    // Node `name` (and the children that inherit from it) moving at β, given as the text
    // "bx,by,bz" --velocity takes; InputError with --velocity's messages.
    void setVelocity(const std::string& name, const std::string& beta);

    // What a render starts from: a copy, which the job may change.
    SceneDesc desc() const { return desc_; }
    const std::shared_ptr<BvhPool>& bvhPool() const { return bvhPool_; }

private:
    LoadOptions load_;
    SceneDesc desc_;
    SceneNodes nodes_;
    std::map<std::string, Vec3> velocities_;  // set_velocity's, by node name
    std::shared_ptr<BvhPool> bvhPool_ = std::make_shared<BvhPool>();
};

}  // namespace terrell::python
