# Shared by the tests of `import terrell`: the CLI the module is compared with, the scenes, and
# a scene with a large static mesh, where rebuilding what did not change would show.
import os
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
CUBE = str(ROOT / "data" / "scenes" / "terrell-cube.gltf")
CORNELL = str(ROOT / "tests" / "data" / "cornell.gltf")
TINY = dict(width=32, height=18, spp=4)   # a few milliseconds per render


def cli():
    return os.environ.get("TERRELL_CLI") or str(ROOT / "build" / "terrell")


def run_cli(*args):
    """`terrell ARGS...`: (exit status, stderr)."""
    p = subprocess.run([cli(), *map(str, args)], capture_output=True, text=True, timeout=300)
    return p.returncode, p.stderr


def cli_error(*args):
    """What `terrell ARGS...` prints after 'terrell: error: '."""
    status, err = run_cli(*args)
    assert status == 1, err
    lines = err.strip().splitlines()
    assert lines[-1].startswith("terrell: error: "), err
    return lines[-1][len("terrell: error: "):]


@pytest.fixture(scope="session")
def big_scene(tmp_path_factory):
    """A static sphere of 160,000 triangles (its BVH takes far longer to build than the rest)
    behind a small moving cube: the shape of a β sweep over one body in a detailed set."""
    sys.path.insert(0, str(ROOT / "data" / "scenes"))
    from gltf_builder import GltfBuilder, box, look_at, uv_sphere
    b = GltfBuilder()
    grey = b.add_material("Grey", terrell={"bsdf": "lambert", "reflectance": 0.5})
    glow = b.add_material("Glow", terrell={"bsdf": "lambert", "reflectance": 0.2,
                                           "emission": {"blackbody": 5000, "scale": 2}})
    b.add_node("Set", mesh=b.add_mesh("Set", uv_sphere(3.0, 400, 200, center=(0, 0, -6)), grey))
    b.add_node("Body", mesh=b.add_mesh("Body", box((0.5, 0.5, 0.5)), glow),
               translation=(0, 0, 0), velocity=(0.3, 0, 0), extras={"anchor": "apparent"})
    b.add_node("Camera", camera=b.add_camera("Camera", yfov=0.8, aspect=16 / 9),
               **look_at((0, 0, 4), (0, 0, 0)))
    b.set_scene(camera="Camera", environment={"cie": "D65", "scale": 0.2})
    path = tmp_path_factory.mktemp("scenes") / "big.gltf"
    b.write(str(path))
    return str(path)
