# A β sweep with the Python module: a glowing cube crossing the view, its mean colour and Doppler
# factor as its speed goes from 0 to 0.9 c (the exact model; --model sfarti2009 for the paper's).
#   PYTHONPATH=build python3 examples/beta_sweep.py [--width 160 --spp 64 --steps 10]
#                                                   [--plot out/sweep.png]
# The scene is read once; each speed changes one body, so only its BVH is rebuilt.
import argparse
import pathlib
import sys
import tempfile

import numpy as np

import terrell

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "data" / "scenes"))
from gltf_builder import GltfBuilder, box, look_at, plane  # noqa: E402


def write_scene(path):
    """The cube is anchored "apparent": its translation is where the camera sees it, at any
    speed, so the sweep shows the same body in the same place, only faster."""
    b = GltfBuilder()
    glow = b.add_material("Glow", terrell={"bsdf": "lambert", "reflectance": 0.3,
                                           "emission": {"rgb": [0.9, 0.9, 0.9]}})
    floor = b.add_material("Floor", terrell={"bsdf": "lambert", "reflectance": 0.3})
    b.add_node("Cube", mesh=b.add_mesh("Cube", box((1, 1, 1)), glow), translation=(0, 0.6, 0),
               velocity=(0, 0, 0), extras={"anchor": "apparent"})
    b.add_node("Floor", mesh=b.add_mesh("Floor", plane(20, 20), floor))
    b.add_node("Camera", camera=b.add_camera("Camera", yfov=0.5, aspect=16 / 9),
               **look_at((0, 1.2, 6), (0, 0.6, 0)))
    b.set_scene(camera="Camera", environment={"cie": "D65", "scale": 0.1})
    b.write(str(path))


def outside_data(img):
    """The fraction of the glow's spectrum lookups that fell outside its data (terrell's
    terrell:outsideData metadata): at high speed the visible band comes from the rest frame's
    ultraviolet, beyond the 300 nm where the tables end, so the colour there is not measured."""
    for key, value in img.metadata.items():
        if key.startswith("terrell:outsideData:materials") and key.endswith("emission"):
            n, d = value.split("/")
            return int(n) / int(d)
    return 0.0


def chromaticity(xyz):
    s = xyz.sum()
    return (xyz[0] / s, xyz[1] / s) if s > 0 else (float("nan"), float("nan"))


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--width", type=int, default=160)
    p.add_argument("--spp", type=int, default=64)
    p.add_argument("--steps", type=int, default=10)
    p.add_argument("--model", default="lorentz")
    p.add_argument("--plot", help="a PNG of x, y and D against beta (needs matplotlib)")
    a = p.parse_args()

    with tempfile.TemporaryDirectory() as folder:
        path = pathlib.Path(folder) / "sweep.gltf"
        write_scene(path)
        scene = terrell.Scene.load(str(path))
    cube = scene.nodes.index("Cube")  # its glTF index: the object AOV
    rows = []
    print("%6s %8s %8s %10s %8s %8s %8s %8s" % ("beta", "x", "y", "Y", "D", "outside", "built", "ms"))
    for k in range(a.steps):
        beta = 0.9 * k / max(1, a.steps - 1)
        scene.set_velocity("Cube", (beta, 0, 0))
        img = terrell.render(scene, width=a.width, spp=a.spp, model=a.model,
                             aovs=["object", "doppler"])
        body = img.aov["object"] == cube
        xyz = img.xyz[body].mean(axis=0)
        x, y = chromaticity(xyz)
        d = float(img.aov["doppler"][body].mean())
        rows.append((beta, x, y, xyz[1], d))
        print("%6.2f %8.4f %8.4f %10.4g %8.4f %7.0f%% %8d %8.1f" % (beta, x, y, xyz[1], d,
              100 * outside_data(img), img.stats["bvhs_built"], 1000 * img.stats["build_seconds"]))
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        r = np.array(rows)
        fig, ax = plt.subplots(figsize=(6, 3.5))
        for col, label in ((1, "x"), (2, "y"), (4, "D")):
            ax.plot(r[:, 0], r[:, col], marker="o", label=label)
        ax.set_xlabel("β")
        ax.legend()
        fig.tight_layout()
        fig.savefig(a.plot, dpi=120)


if __name__ == "__main__":
    main()
