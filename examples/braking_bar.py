# A glowing bar that moves at 0.9 c and stops (docs/physics.md 13; the README's picture):
#   python3 examples/braking_bar.py out/brake.gltf
#   for t in 47 50.3 51.8 56; do build/terrell render out/brake.gltf --time $t --exposure -2 \
#       --width 480 --height 270 --spp 256 -o out/brake-$t.exr --preview out/brake-$t.png; done
# The camera sees the light of the stop (t = 40) reach it from the bar's near end at t = 49.6 and
# from its far end at t = 52.8; in between, both pieces of the world line at once.
import sys
import os
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "scenes"))
from gltf_builder import GltfBuilder, box, grid_plane, look_at, merge
b = GltfBuilder()
floor = b.add_material("Floor", terrell={"bsdf": "lambert", "reflectance": 0.5})
glow = b.add_material("Glow", terrell={"bsdf": "lambert", "reflectance": 0.3,
                                       "emission": {"blackbody": 6000, "scale": 1.5}})
b.add_node("Floor", mesh=b.add_mesh("Floor", grid_plane(60, 60, 30, 30, y=0.0), floor))
# A bar 6 m long along x, at rest shape; animated: x from -36 to 0 over t = 0 ... 40 s (beta
# 0.9), then stops (timeScale 1: an animation second is a metre of light travel).
bar = b.add_mesh("Bar", merge(box((6, 1, 1), (0, 0.5, 0)), box((0.6, 1.6, 1.2), (2.7, 0.8, 0))), glow)
times = b.add_accessor([0.0, 40.0], "SCALAR", target=None)
b.gltf["accessors"][times]["min"] = [0.0]; b.gltf["accessors"][times]["max"] = [40.0]
moves = b.add_accessor([(-36, 0, -10), (0, 0, -10)], "VEC3", target=None)
b.add_node("Bar", mesh=bar, translation=(-36, 0, -10))
b.add_node("Camera", camera=b.add_camera("Camera", yfov=0.9, aspect=16 / 9), **look_at((6, 1.8, -1), (-1.5, 0.5, -10)))
b.set_scene(camera="Camera", environment={"cie": "D65", "scale": 0.12})
b.gltf["scenes"][0]["extras"]["terrell"]["timeScale"] = 1.0
b.gltf["animations"] = [{"channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}}],
                         "samplers": [{"input": times, "output": moves, "interpolation": "LINEAR"}]}]
b.write(sys.argv[1])
