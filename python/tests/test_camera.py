# A moving camera from Python: scene.set_velocity on the camera's node and render's
# camera_velocity keyword fly the camera through the scene (docs/physics.md 10), as the file's
# extras.velocity and --camera-velocity do.
import numpy as np
import pytest

import terrell
from conftest import CUBE, TINY, run_cli

# terrell-cube's camera looks along -Z. Not faster: at D = 1.29 ahead the visible band comes
# from 490-1000 nm of the scene, and its RGB lamps' light ends at 830 nm.
FORWARD = (0.0, 0.0, -0.25)


def camera_velocity(img):
    return tuple(map(float, img.metadata["terrell:cameraVelocity"].split(",")))


def test_set_velocity_on_the_camera_node_moves_the_camera():
    scene = terrell.Scene.load(CUBE)
    rest = terrell.render(scene, **TINY)
    assert camera_velocity(rest) == (0.0, 0.0, 0.0)
    scene.set_velocity("Camera", FORWARD)
    flying = terrell.render(scene, **TINY)
    assert camera_velocity(flying) == FORWARD
    # The bodies keep their own velocities: only the camera moves.
    assert scene.velocities["MovingCube"] == terrell.Scene.load(CUBE).velocities["MovingCube"]
    assert not np.array_equal(rest.rgb, flying.rgb)
    # Flying towards the scene: blue-shifted and beamed, brighter on the whole.
    def blue_share(img):
        return img.rgb[..., 2].sum() / img.rgb.sum()
    assert blue_share(flying) > 1.1 * blue_share(rest)
    assert flying.xyz[..., 1].mean() > 1.3 * rest.xyz[..., 1].mean()
    # Back at rest: the first image again, bit for bit.
    scene.set_velocity("Camera", (0, 0, 0))
    again = terrell.render(scene, **TINY)
    assert camera_velocity(again) == (0.0, 0.0, 0.0)
    assert np.array_equal(again.rgb, rest.rgb)


def test_camera_velocity_keyword_renders_what_set_velocity_and_the_cli_render(tmp_path):
    keyword = terrell.render(terrell.Scene.load(CUBE), camera_velocity=FORWARD, **TINY)
    scene = terrell.Scene.load(CUBE)
    scene.set_velocity("Camera", FORWARD)
    by_node = terrell.render(scene, **TINY)
    assert camera_velocity(keyword) == camera_velocity(by_node) == FORWARD
    assert np.array_equal(keyword.rgb, by_node.rgb)
    status, err = run_cli("render", CUBE, "--width", 32, "--height", 18, "--spp", 4,
                          "--camera-velocity", "0,0,-0.25", "-q", "-o", tmp_path / "cli.exr")
    assert status == 0, err
    channels, metadata = terrell.read_exr(str(tmp_path / "cli.exr"))
    assert np.array_equal(keyword.rgb, np.stack([channels[c] for c in "RGB"], axis=-1))
    assert metadata["terrell:cameraVelocity"] == keyword.metadata["terrell:cameraVelocity"]
    # The keyword wins over the node's velocity, for that render only.
    assert camera_velocity(terrell.render(scene, camera_velocity=(0, 0, 0), **TINY)) == (0, 0, 0)
    assert camera_velocity(terrell.render(scene, **TINY)) == FORWARD


def test_a_moving_camera_under_the_papers_model_is_an_input_error():
    scene = terrell.Scene.load(CUBE)
    scene.set_velocity("Camera", FORWARD)
    with pytest.raises(terrell.InputError, match="--model sfarti2009: a moving camera"):
        terrell.render(scene, model="sfarti2009", **TINY)
    with pytest.raises(terrell.InputError, match="--camera-velocity"):
        terrell.render(scene, camera_velocity=(0, 0, 1.5), **TINY)
