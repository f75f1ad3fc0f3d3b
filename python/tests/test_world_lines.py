# glTF translation animations as world lines (docs/physics.md 13): an animation at constant
# velocity renders as extras.velocity does, bit for bit, for a body and for the camera.
import subprocess
import sys

import numpy as np

import terrell
from conftest import ROOT, cli

sys.path.insert(0, str(ROOT / "data" / "scenes"))
from gltf_builder import GltfBuilder, look_at, uv_sphere  # noqa: E402


def scene(path, body_velocity=None, body_keys=None, camera_velocity=None, camera_keys=None):
    b = GltfBuilder()
    grey = b.add_material("Grey", terrell={"bsdf": "lambert", "reflectance": 0.6})
    extras = {"velocity": list(body_velocity)} if body_velocity else None
    b.add_node("Ball", mesh=b.add_mesh("Ball", uv_sphere(1.0, 48, 24), grey), translation=(-1, 0, -6),
               extras=extras)
    cam_extras = {"velocity": list(camera_velocity)} if camera_velocity else None
    b.add_node("Camera", camera=b.add_camera("Camera", yfov=0.9, aspect=16 / 9), extras=cam_extras,
               **look_at((0, 0, 0), (0, 0, -6)))
    b.set_scene(camera="Camera", environment={"blackbody": 6500, "scale": 1e-3})
    animations = []
    for node, keys in ((0, body_keys), (1, camera_keys)):
        if keys:
            times = b.add_accessor([k[0] for k in keys], "SCALAR", target=None)
            b.gltf["accessors"][times].update(min=[keys[0][0]], max=[keys[-1][0]])
            values = b.add_accessor([k[1] for k in keys], "VEC3", target=None)
            animations.append({"channels": [{"sampler": 0, "target": {"node": node, "path": "translation"}}],
                               "samplers": [{"input": times, "output": values}]})
    if animations:
        b.gltf["animations"] = animations
        b.gltf["scenes"][0]["extras"]["terrell"]["timeScale"] = 1.0
    b.write(str(path))
    return str(path)


def render(path, out, time):
    subprocess.run([cli(), "render", path, "--width", "48", "--height", "27", "--spp", "4", "--time", str(time),
                    "-q", "-o", str(out)], check=True, timeout=300)
    channels, attrs = terrell.read_exr(str(out))
    return channels, attrs


def test_a_body_animated_at_constant_velocity_renders_as_its_velocity(tmp_path):
    # 2 m in 4 m of time, exactly 0.5 c; seen at t_c = 7 its light left at t ≈ 1, inside the keys.
    uniform = scene(tmp_path / "uniform.gltf", body_velocity=(0.5, 0, 0))
    keys = [(0.0, (-1, 0, -6)), (2.0, (0, 0, -6)), (4.0, (1, 0, -6))]
    animated = scene(tmp_path / "animated.gltf", body_keys=keys)
    a, _ = render(uniform, tmp_path / "u.exr", 7)
    b, attrs = render(animated, tmp_path / "a.exr", 7)
    for c in "RGB":
        assert np.array_equal(a[c], b[c]), c
    # Before the keys and after them the body is at rest at their ends: other pictures.
    c, _ = render(animated, tmp_path / "late.exr", 30)
    d, _ = render(uniform, tmp_path / "ulate.exr", 30)
    assert not np.array_equal(c["R"], d["R"])


def test_an_animated_camera_renders_as_its_velocity(tmp_path):
    uniform = scene(tmp_path / "cu.gltf", camera_velocity=(0, 0, -0.5))
    keys = [(0.0, (0, 0, 0)), (4.0, (0, 0, -2))]
    animated = scene(tmp_path / "ca.gltf", camera_keys=keys)
    a, ua = render(uniform, tmp_path / "cu.exr", 2)
    b, ba = render(animated, tmp_path / "ca.exr", 2)
    assert ba["terrell:cameraVelocity"] == ua["terrell:cameraVelocity"]
    for c in "RGB":
        assert np.array_equal(a[c], b[c]), c


def test_other_geometries_refuse_an_animated_body(tmp_path):
    animated = scene(tmp_path / "animated.gltf", body_keys=[(0.0, (-1, 0, -6)), (4.0, (1, 0, -6))])
    p = subprocess.run([cli(), "render", animated, "--model", "sfarti2009", "-o", str(tmp_path / "x.exr")],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 1
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and '--geometry snapshot: "Ball" is animated' in lines[0], p.stderr


def test_the_braking_bar_of_the_readme_shows_both_pieces_only_while_the_stop_is_seen(tmp_path):
    # examples/braking_bar.py: the bar stops at t = 40; the light of the stop reaches the camera
    # from its near end at t = 49.6 and from its far end at t = 52.8 (README, "Accelerated
    # motion"). The first-hit Doppler factor on the bar: above 1 where a moving piece is seen,
    # exactly 1 where the piece at rest is.
    gltf = str(tmp_path / "brake.gltf")
    subprocess.run([sys.executable, str(ROOT / "examples" / "braking_bar.py"), gltf], check=True, timeout=60)

    def doppler_on_bar(time):
        out = tmp_path / f"brake-{time}.exr"
        subprocess.run([cli(), "render", gltf, "--width", "160", "--height", "90", "--spp", "1", "--time",
                        str(time), "--aov", "doppler,object", "-q", "-o", str(out)], check=True, timeout=300)
        channels, _ = terrell.read_exr(str(out))
        return channels["doppler.D"][channels["object.id"] == 1]

    before, during, after = doppler_on_bar(47), doppler_on_bar(50.3), doppler_on_bar(56)
    assert before.size > 50 and np.all(before > 1.2)
    assert np.sum(during > 1.2) > 20 and np.sum(during == 1.0) > 20
    assert after.size > 50 and np.all(after == 1.0)
