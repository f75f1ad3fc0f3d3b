# The image terrell.render returns: its arrays, its metadata, and that they are what
# `terrell render` writes for the same options.
import numpy as np
import pytest

import terrell
from conftest import CUBE, TINY, run_cli


@pytest.fixture(scope="module")
def cube():
    return terrell.Scene.load(CUBE)


def test_arrays_have_the_image_shape_and_own_their_memory(cube):
    img = terrell.render(cube, aovs=["alpha", "depth", "normal", "object", "doppler", "time"],
                         spectral=(400, 700, 50), **TINY)
    assert (img.width, img.height) == (32, 18)
    for name, a in [("rgb", img.rgb), ("xyz", img.xyz)]:
        assert a.shape == (18, 32, 3) and a.dtype == np.float32, name
        assert a.flags.owndata or a.base is not None
    assert img.spectral.shape == (18, 32, 7) and img.spectral.dtype == np.float32
    assert img.wavelengths.tolist() == [400, 450, 500, 550, 600, 650, 700]
    shapes = {k: (v.shape, v.dtype) for k, v in img.aov.items()}
    assert shapes == {"alpha": ((18, 32), np.float32), "depth": ((18, 32), np.float32),
                      "normal": ((18, 32, 3), np.float32), "object": ((18, 32), np.int32),
                      "doppler": ((18, 32), np.float32), "time": ((18, 32), np.float32)}
    assert img.xyz[..., 1].mean() > 0
    # The arrays outlive the image they came from.
    rgb, depth = img.rgb, img.aov["depth"]
    del img
    assert np.isfinite(rgb).all() and depth.max() > 0


def test_no_spectral_or_aovs_unless_asked(cube):
    img = terrell.render(cube, **TINY)
    assert img.spectral is None and img.wavelengths is None and img.aov == {}


def test_rgb_and_metadata_equal_the_clis_exr(cube, tmp_path):
    options = ["--width", 32, "--height", 18, "--spp", 4, "--seed", 7, "--aov", "alpha,object",
               "--spectral", "400:700:100", "--colorspace", "ACEScg"]
    status, err = run_cli("render", CUBE, *options, "-q", "-o", tmp_path / "cli.exr")
    assert status == 0, err
    channels, metadata = terrell.read_exr(str(tmp_path / "cli.exr"))
    img = terrell.render(cube, width=32, height=18, spp=4, seed=7, aovs=["alpha", "object"],
                         spectral=(400, 700, 100), colorspace="ACEScg")
    rgb = np.stack([channels[c] for c in "RGB"], axis=-1)
    assert np.array_equal(img.rgb, rgb)
    assert np.array_equal(img.aov["alpha"], channels["A"])
    assert np.array_equal(img.aov["object"], channels["object.id"].astype(np.int32))
    assert np.array_equal(img.spectral[..., 2], channels["S0.600,000000nm"])
    varying = {"terrell:renderSeconds", "terrell:ocioConfig"}
    assert set(img.metadata) == set(metadata) - {"chromaticities"}
    for key in set(metadata) - varying - {"chromaticities"}:
        assert img.metadata[key] == metadata[key], key
    assert img.metadata["oiio:ColorSpace"] == "ACEScg"


def test_save_writes_the_files_the_cli_writes(cube, tmp_path):
    img = terrell.render(cube, seed=3, **TINY)
    img.save(str(tmp_path / "py.exr"), preview=str(tmp_path / "py.png"))
    status, err = run_cli("render", CUBE, "--width", 32, "--height", 18, "--spp", 4, "--seed", 3,
                          "-q", "-o", tmp_path / "cli.exr", "--preview", tmp_path / "cli.png")
    assert status == 0, err
    ours, ours_meta = terrell.read_exr(str(tmp_path / "py.exr"))
    theirs, theirs_meta = terrell.read_exr(str(tmp_path / "cli.exr"))
    assert ours.keys() == theirs.keys()
    for name in ours:
        assert np.array_equal(ours[name], theirs[name]), name
    assert ours_meta["terrell:previewExposure"] == theirs_meta["terrell:previewExposure"]
    assert (tmp_path / "py.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (tmp_path / "py.png").stat().st_size == (tmp_path / "cli.png").stat().st_size
    with pytest.raises(terrell.InputError, match=r"^save: path: '.*x.png': must end in .exr$"):
        img.save(str(tmp_path / "x.png"))


def test_metadata_names_the_model_and_the_velocity_set():
    cube = terrell.Scene.load(CUBE)
    img = terrell.render(cube, model="sfarti2009", **TINY)
    assert img.metadata["terrell:model"] == "sfarti2009"
    assert img.metadata["terrell:geometry"] == "snapshot"
    assert img.metadata["terrell:interrupted"] == 0
    assert img.metadata["terrell:spp"] == 4
    cube.set_velocity("MovingCube", (0.5, 0, 0))
    img = terrell.render(cube, **TINY)
    assert img.metadata["terrell:model"] == "lorentz"
    assert img.metadata["terrell:group1:beta"] == "0.5,0,0"
    assert cube.velocities["MovingCube"] == (0.5, 0.0, 0.0)
    assert cube.velocities["StaticCube"] == (0.0, 0.0, 0.0)


def test_scene_lists_its_nodes_and_cameras(cube):
    assert cube.nodes == ["Floor", "Backdrop", "MovingCube", "StaticCube", "Lamp", "Camera"]
    assert set(cube.velocities) == {"Floor", "Backdrop", "MovingCube", "StaticCube"}
    assert cube.cameras == ["Camera"]
    assert cube.path == CUBE


def test_set_velocity_renders_what_the_clis_velocity_renders(tmp_path):
    scene = terrell.Scene.load(CUBE)
    scene.set_velocity("MovingCube", (0.25, 0, -0.5))
    img = terrell.render(scene, **TINY)
    status, err = run_cli("render", CUBE, "--width", 32, "--height", 18, "--spp", 4,
                          "--velocity", "MovingCube=0.25,0,-0.5", "-q", "-o", tmp_path / "cli.exr")
    assert status == 0, err
    channels, metadata = terrell.read_exr(str(tmp_path / "cli.exr"))
    assert np.array_equal(img.rgb, np.stack([channels[c] for c in "RGB"], axis=-1))
    assert img.metadata["terrell:group1:beta"] == metadata["terrell:group1:beta"] == "0.25,0,-0.5"
