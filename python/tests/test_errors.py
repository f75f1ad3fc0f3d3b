# Every mistake raises terrell.InputError with the line `terrell render` prints after
# "terrell: error: " for the same mistake.
import pytest

import terrell
from conftest import CORNELL, CUBE, TINY, cli_error


@pytest.fixture
def cube():
    return terrell.Scene.load(CUBE)


def raised(f, *args, **kwargs):
    with pytest.raises(terrell.InputError) as e:
        f(*args, **kwargs)
    return str(e.value)


@pytest.mark.parametrize("keywords, options", [
    (dict(spp=0), ["--spp", "0"]),
    (dict(spp=2.5), ["--spp", "2.5"]),
    (dict(width=-1), ["--width", "-1"]),
    (dict(wavelengths=17), ["--wavelengths", "17"]),
    (dict(colorspace="sRGB - Display"), ["--colorspace", "sRGB - Display"]),
    (dict(colorspace="no such space"), ["--colorspace", "no such space"]),
    (dict(model="newton"), ["--model", "newton"]),
    (dict(geometry="curved"), ["--geometry", "curved"]),
    (dict(slice_dt=0.1), ["--slice-dt", "0.1"]),
    (dict(spectral=(300, 700, 10)), ["--spectral", "300:700:10"]),
    (dict(aovs=["alpha", "colour"]), ["--aov", "alpha,colour"]),
    (dict(crop=(0, 0, 64, 9)), ["--crop", "0,0,64,9"]),
    (dict(samples=(2, 9)), ["--samples", "2:9"]),
    (dict(camera="Nobody"), ["--camera", "Nobody"]),
    (dict(tolerance=1.5), ["--tolerance", "1.5"]),
    (dict(time_limit=0), ["--time-limit", "0"]),
    (dict(seed=-3), ["--seed", "-3"]),
])
def test_bad_options_give_the_clis_message(cube, keywords, options):
    args = dict(TINY)
    args.update(keywords)
    cli = ["--width", "32", "--height", "18", "--spp", "4"] + options
    assert raised(terrell.render, cube, **args) == cli_error("render", CUBE, *cli, "-q", "-o", "/tmp/x.exr")


def test_unknown_node_lists_the_nodes_as_the_cli_does(cube):
    message = raised(cube.set_velocity, "Nope", (0.5, 0, 0))
    assert message == cli_error("render", CUBE, "--velocity", "Nope=0.5,0,0", "-q", "-o", "/tmp/x.exr")
    assert '(nodes: "Floor", "Backdrop", "MovingCube"' in message


@pytest.mark.parametrize("beta, text", [((1, 0, 0), "1,0,0"), ((0.8, 0.8, 0), "0.8,0.8,0"),
                                        ((0.5, 0), "0.5,0"), (("a", 0, 0), "a,0,0")])
def test_bad_velocity_gives_the_clis_message(cube, beta, text):
    message = raised(cube.set_velocity, "MovingCube", beta)
    assert message == cli_error("render", CUBE, "--velocity", "MovingCube=" + text, "-q", "-o", "/tmp/x.exr")
    # A refused velocity changes nothing.
    assert cube.velocities["MovingCube"] == pytest.approx((0.7368, 0, 0.5168))


def test_missing_and_malformed_scenes_give_the_loaders_message(tmp_path):
    missing = str(tmp_path / "missing.gltf")
    assert raised(terrell.Scene.load, missing) == cli_error("render", missing, "-q", "-o", "/tmp/x.exr")
    bad = tmp_path / "bad.gltf"
    bad.write_text('{"asset": {"version": "2.0"}, "nodes": [{"mesh": 7}]}')
    assert raised(terrell.Scene.load, str(bad)) == cli_error("render", bad, "-q", "-o", "/tmp/x.exr")


def test_a_punctual_light_cannot_move(tmp_path):
    message = raised(terrell.Scene.load(CORNELL).set_velocity, "Bulb", (0.1, 0, 0))
    assert message == cli_error("render", CORNELL, "--velocity", "Bulb=0.1,0,0", "-q", "-o", "/tmp/x.exr")
    assert "punctual lights are at rest" in message


def test_unknown_keywords_are_a_type_error(cube):
    with pytest.raises(TypeError, match="unexpected keyword argument 'sppp'"):
        terrell.render(cube, sppp=4)
