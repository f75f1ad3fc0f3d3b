# A β sweep reloads nothing and rebuilds only what its velocity change invalidates: the file is
# read once, and the BVHs of velocity groups whose triangles did not change are reused.
import os
import shutil

import numpy as np

import terrell
from conftest import CUBE, TINY


def test_renders_after_load_read_no_file(tmp_path):
    path = tmp_path / "cube.gltf"
    shutil.copy(CUBE, path)
    scene = terrell.Scene.load(str(path))
    os.remove(path)
    for beta in (0.0, 0.5, 0.9):
        scene.set_velocity("MovingCube", (beta, 0, 0))
        img = terrell.render(scene, **TINY)
        groups = img.metadata["terrell:velocityGroups"]
        assert groups == (2 if beta else 1)
        moving = img.metadata["terrell:group%d:beta" % (groups - 1)]
        assert tuple(map(float, moving.split(","))) == (beta, 0, 0)
    assert scene.velocities["MovingCube"] == (0.9, 0, 0)


def test_a_sweep_rebuilds_only_the_moving_group(big_scene):
    scene = terrell.Scene.load(big_scene)
    first = terrell.render(scene, **TINY)
    assert (first.stats["bvhs_built"], first.stats["bvhs_reused"]) == (2, 0)
    later = []
    for beta in (0.4, 0.5, 0.6):
        scene.set_velocity("Body", (beta, 0, 0))
        later.append(terrell.render(scene, **TINY))
        assert (later[-1].stats["bvhs_built"], later[-1].stats["bvhs_reused"]) == (1, 1)
    # The static set's BVH, 160,000 triangles, is most of the first build.
    cheapest = min(img.stats["build_seconds"] for img in later)
    assert cheapest < 0.5 * first.stats["build_seconds"], (cheapest, first.stats["build_seconds"])
    # Nothing changed: nothing is rebuilt.
    again = terrell.render(scene, **TINY)
    assert (again.stats["bvhs_built"], again.stats["bvhs_reused"]) == (0, 2)
    assert np.array_equal(again.rgb, later[-1].rgb)


def test_reused_bvhs_render_the_image_a_fresh_scene_renders(big_scene):
    swept = terrell.Scene.load(big_scene)
    for beta in (0.1, 0.7):
        swept.set_velocity("Body", (beta, 0, 0))
        terrell.render(swept, **TINY)
    fresh = terrell.Scene.load(big_scene)
    fresh.set_velocity("Body", (0.7, 0, 0))
    a, b = terrell.render(swept, **TINY), terrell.render(fresh, **TINY)
    assert a.stats["bvhs_reused"] == 2 and b.stats["bvhs_reused"] == 0
    assert np.array_equal(a.rgb, b.rgb)
    # The body is where it was authored to be seen (anchor apparent), whatever its speed.
    assert a.metadata["terrell:group1:beta"] == "0.69999999999999996,0,0"
