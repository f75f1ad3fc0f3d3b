# A sphere passing the camera at half the speed of light: the smallest moving scene.
#   python3 examples/minimal_scene.py out/minimal.gltf
#   build/terrell render out/minimal.gltf -o out/minimal.exr --preview out/minimal.png --spp 256
import sys
sys.path.insert(0, "data/scenes")
from gltf_builder import GltfBuilder, look_at, plane, seen_at, uv_sphere

b = GltfBuilder()
white = b.add_material("White", terrell={"bsdf": "lambert", "reflectance": 0.8})
floor = b.add_material("Floor", terrell={"bsdf": "lambert", "reflectance": 0.3})
camera = (0.0, 1.0, 6.0)
beta = [0.5, 0.0, 0.0]            # fractions of c, glTF axes (Y up)
where = (0.0, 1.0, 0.0)           # where the camera sees the sphere's centre at t_c = 0
b.add_node("Ball", mesh=b.add_mesh("Ball", uv_sphere(0.8, 128, 64), white),
           translation=seen_at(where, beta, camera), velocity=beta)
b.add_node("Floor", mesh=b.add_mesh("Floor", plane(20, 20), floor))
b.add_node("Sun", light=b.add_light("Sun", "directional", spectrum={"blackbody": 5800, "scale": 2}),
           **look_at((3, 6, 4), (0, 0, 0)))
b.add_node("Camera", camera=b.add_camera("Camera", yfov=0.6, aspect=16 / 9), **look_at(camera, where))
b.set_scene(camera="Camera", environment={"cie": "D65", "scale": 0.2})
b.write(sys.argv[1])
