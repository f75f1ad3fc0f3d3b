#!/usr/bin/env python3
"""Builds the shipped scenes and the loader's test data with gltf_builder.py.

    python3 data/scenes/make_scenes.py        (from anywhere; paths are relative to the repo)
    python3 data/scenes/make_scenes.py --static-twins DIR
                                              only writes DIR/<demo>-static.gltf: each demo
                                              with its moving bodies at rest where they are
                                              seen at t_c = 0 (the c → ∞ picture, to compare)
    python3 data/scenes/make_scenes.py --bench-sphere FILE
                                              only writes FILE: a 65k-triangle sphere at β = 0.9
                                              in view, the scene `make bench` times moving
                                              against at rest

Writes
    data/scenes/materials.gltf            a static material showcase (lambert, mirror, glass, gold,
                                          blackbody area light, sky, camera "Camera")
    data/scenes/penrose-sphere.gltf       demo: checkered sphere at β = 0.9 + static twin
    data/scenes/terrell-cube.gltf         demo: coloured cube at β = 0.9 + static twin
    data/scenes/arch-flight.gltf          demo: the camera flying through arches at rest, β = 0.8
    data/scenes/car-headlights.gltf       demo: car with emissive headlights at β = 0.6, dusk
    data/scenes/doppler-spheres.gltf      demo: white spheres at β = −0.4 .. +0.4 along the view
    data/scenes/starfield.gltf            demo: the camera flying through the bright stars at β = 0.9
                                          (cameras at 0.99 and at rest too); stars/bsc5.csv
    data/scenes/cornell-embree.gltf       the Cornell box of Embree's tutorial path tracer (embree-tools'
                                          cornell_box.obj and .ecs), for `terrell bench --embree`
    tests/data/furnace_lambert.gltf       closed lambert sphere (0.8) in a uniform sky of 1
    tests/data/furnace_mirror.gltf        the same sphere as a perfect mirror
    tests/data/cornell.gltf               tiny Cornell-like box: emissive ceiling quad + point light
    tests/data/photometric_floor.gltf     a white floor under a 54,351 cd point light (glTF units)
    tests/data/loader_hierarchy.gltf/.glb loader tests: hierarchy, velocities, materials, extras
    tests/data/bad/*                      one malformed file per loader error case
"""

import copy
import json
import math
import os
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from gltf_builder import (FLOAT, UNSIGNED_SHORT, GltfBuilder, box, box_arch, cylinder,  # noqa: E402
                          grid_plane, half_torus, look_at, merge, partition, plane, quad,
                          quat_axis_angle, seen_at, transform, triangle_count, uv_sphere)

REPO = os.path.normpath(os.path.join(HERE, "..", ".."))
TEST_DATA = os.path.join(REPO, "tests", "data")


def lambert(b, name, rgb=None, value=None):
    refl = {"rgb": list(rgb)} if rgb is not None else value
    return b.add_material(name, base_color=tuple(rgb or (value, value, value)) + (1,),
                          terrell={"bsdf": "lambert", "reflectance": refl})


# ---------------------------------------------------------------------------------------

def showcase_metals_and_glass(b):
    """The materials scene's mirror, BK7 glass and gold, in that order."""
    mirror = b.add_material("Mirror", base_color=(0.95, 0.95, 0.95, 1), metallic=1.0,
                            roughness=0.0, terrell={"bsdf": "mirror", "reflectance": 0.95})
    glass = b.add_material("Glass", roughness=0.0, transmission=1.0, ior=1.5168,
                           terrell={"bsdf": "glass", "ior": "BK7"})
    gold = b.add_material("Gold", base_color=(1.0, 0.766, 0.336, 1), metallic=1.0,
                          roughness=0.25)
    return mirror, glass, gold


def default_scene():
    b = GltfBuilder()
    ground = lambert(b, "Ground", rgb=(0.6, 0.6, 0.58))
    red = lambert(b, "RedPaint", rgb=(0.75, 0.12, 0.1))
    blue = lambert(b, "BluePaint", rgb=(0.1, 0.25, 0.7))
    mirror, glass, gold = showcase_metals_and_glass(b)
    lamp = b.add_material("AreaLight", base_color=(0, 0, 0, 1), emissive=(1.0, 0.85, 0.7),
                          emissive_strength=15.0,
                          terrell={"bsdf": "lambert", "reflectance": 0.0,
                                   "emission": {"blackbody": 4500, "scale": 15.0}})

    r = 0.6
    sphere = uv_sphere(r, 64, 32)
    nodes = [
        b.add_node("Ground", mesh=b.add_mesh("Ground", plane(30, 30), ground)),
        b.add_node("RedSphere", mesh=b.add_mesh("RedSphere", sphere, red),
                   translation=[-2.1, r, 0.0]),
        b.add_node("MirrorSphere", mesh=b.add_mesh("MirrorSphere", sphere, mirror),
                   translation=[-0.7, r, -0.4]),
        b.add_node("GlassSphere", mesh=b.add_mesh("GlassSphere", sphere, glass),
                   translation=[0.7, r, 0.3]),
        b.add_node("GoldSphere", mesh=b.add_mesh("GoldSphere", sphere, gold),
                   translation=[2.1, r, -0.2]),
        b.add_node("BlueBox", mesh=b.add_mesh("BlueBox", box((0.8, 0.8, 0.8)), blue),
                   translation=[0.0, 0.4, -2.0],
                   rotation=quat_axis_angle((0, 1, 0), math.radians(30))),
        b.add_node("AreaLight", mesh=b.add_mesh("AreaLight", plane(2, 2, facing_down=True), lamp),
                   translation=[0.5, 4.5, 1.5]),
    ]
    cam = b.add_camera("Camera", yfov=0.55, aspect=1.5)
    nodes.append(b.add_node("Camera", camera=cam, **look_at((0, 1.8, 6.5), (0, 0.5, 0))))
    b.set_scene(nodes, camera="Camera",
                environment={"rgb": [0.55, 0.65, 0.85], "scale": 0.4})
    return b


def furnace(bsdf):
    b = GltfBuilder()
    terrell = {"bsdf": bsdf, "reflectance": 0.8 if bsdf == "lambert" else 1.0}
    m = b.add_material("Furnace" + bsdf.capitalize(), base_color=(0.8, 0.8, 0.8, 1),
                       terrell=terrell)
    b.add_node("Sphere", mesh=b.add_mesh("Sphere", uv_sphere(1.0, 64, 32), m))
    # Distance 2.6: the sphere subtends 22.6° of the 24° half field of view.
    cam = b.add_camera("Camera", yfov=math.radians(48), aspect=1.0)
    b.add_node("Camera", camera=cam, translation=[0, 0, 2.6])
    b.set_scene(camera="Camera", environment=1.0)
    return b


def photometric_floor():
    """A white Lambertian floor (ρ = 0.8) 2 m under a KHR point light of 54,351 cd (what
    Blender writes for a 1000 W lamp: 1000 · 683 / 4π): photometric units, read as glTF says."""
    b = GltfBuilder()
    floor = lambert(b, "Floor", value=0.8)
    b.add_node("Floor", mesh=b.add_mesh("Floor", plane(20, 20), floor))
    lamp = b.add_light("Lamp", "point", color=(1, 1, 1), intensity=54351.0)
    b.add_node("Lamp", light=lamp, translation=[0.0, 2.0, 0.0])
    cam = b.add_camera("Camera", yfov=0.02, aspect=1.0)
    b.add_node("Camera", camera=cam, **look_at((0, 3, 3), (0, 0, 0)))
    b.set_scene(camera="Camera", environment=0.0)
    return b


def cornell():
    b = GltfBuilder()
    white = lambert(b, "White", value=0.75)
    red = lambert(b, "Red", rgb=(0.63, 0.065, 0.05))
    green = lambert(b, "Green", rgb=(0.14, 0.45, 0.091))
    lamp = b.add_material("Lamp", base_color=(0, 0, 0, 1),
                          terrell={"bsdf": "lambert", "reflectance": 0.0,
                                   "emission": {"blackbody": 6500, "scale": 12.0}})
    walls = [
        ("Floor", quad((-1, 0, 1), (2, 0, 0), (0, 0, -2)), white),
        ("Ceiling", quad((-1, 2, -1), (2, 0, 0), (0, 0, 2)), white),
        ("Back", quad((-1, 0, -1), (2, 0, 0), (0, 2, 0)), white),
        ("Left", quad((-1, 0, 1), (0, 0, -2), (0, 2, 0)), red),
        ("Right", quad((1, 0, -1), (0, 0, 2), (0, 2, 0)), green),
        ("CeilingLight", quad((-0.25, 1.98, -0.25), (0.5, 0, 0), (0, 0, 0.5)), lamp),
    ]
    for name, geo, mat in walls:
        b.add_node(name, mesh=b.add_mesh(name, geo, mat))
    b.add_node("TallBox", mesh=b.add_mesh("TallBox", box((0.6, 1.2, 0.6)), white),
               translation=[-0.35, 0.6, -0.3],
               rotation=quat_axis_angle((0, 1, 0), math.radians(20)))
    b.add_node("ShortBox", mesh=b.add_mesh("ShortBox", box((0.6, 0.6, 0.6)), white),
               translation=[0.4, 0.3, 0.3],
               rotation=quat_axis_angle((0, 1, 0), math.radians(-20)))
    # KHR_lights_punctual intensity is in candela, scaled by the colour's luminance Y = 0.914
    # (docs/physics.md 9): 39,370 cd × 0.914 = 36,000 cd, about the luminous intensity of a
    # 0.5 W·sr⁻¹·nm⁻¹ white light.
    light = b.add_light("Bulb", "point", color=(1.0, 0.9, 0.8), intensity=39370.0)
    b.add_node("Bulb", light=light, translation=[0.0, 1.6, 0.4])
    cam = b.add_camera("Camera", yfov=0.7, aspect=1.0)
    b.add_node("Camera", camera=cam, **look_at((0, 1, 3.6), (0, 1, 0)))
    b.set_scene(camera="Camera", environment=0.0)
    return b


# ---------------------------------------------------------------------------------------
# demo scenes (relativistic effects; see docs/physics.md 2 for the authoring convention)
#
# A moving node's mesh is its rest-frame shape and its pivot p0 is where it is at world time
# t = 0, moving as p0 + β t. The camera at time t_c sees a point where it was at t_c − s,
# s = its distance then, so a body whose pivot should be SEEN at q is given
#     p0 = q − β (t_c − |q − camera|)                          (gltf_builder.seen_at)
# which is exact for the pivot itself. A body is the subtree below the node that sets the
# velocity: children that inherit it share its pivot and stay glued to it, so a multi-part
# body may be one node with baked parts (transform()) or a node with child nodes.


def checker_floor(b, name, width, depth, tile, shades, y=0.0):
    """Checkerboard of two lambert greys: returns the mesh index and its triangle count."""
    geo = grid_plane(width, depth, int(round(width / tile)), int(round(depth / tile)), y, tile)
    parts = partition(geo, lambda u, v: (math.floor(u) + math.floor(v)) % 2, 2)
    mats = [lambert(b, "%s%d" % (name, i), value=v) for i, v in enumerate(shades)]
    prims = [b.add_primitive(g, m) for g, m in zip(parts, mats)]
    return b.add_mesh(name, primitives=prims), triangle_count(*parts)


def checker_sphere(b, name, radius, mats, segments=48, rings=24, lon=12, lat=6):
    """UV sphere with a lon × lat checker of mats[0]/mats[1]; the meridian band facing +Z
    (towards a camera on +Z) is mats[2] and the one facing −X is mats[3], so that which side
    faces the camera is obvious. Returns the mesh index and its triangle count."""
    front, trailing = int(0.75 * lon) % lon, int(0.5 * lon) % lon   # u = 0.75: +Z, 0.5: −X

    def key(u, v):
        band = int(math.floor(u * lon + 0.5)) % lon
        if band == front:
            return 2
        if band == trailing:
            return 3
        return (band + int(v * lat)) % 2
    parts = partition(uv_sphere(radius, segments, rings), key, 4)
    prims = [b.add_primitive(g, m) for g, m in zip(parts, mats)]
    return b.add_mesh(name, primitives=prims), triangle_count(*parts)


def checker_cube(b, name, size, face_mats, white, n=3):
    """Cube with one colour per face (order +X, −X, +Y, −Y, +Z, −Z), each face an n × n
    checker of its colour and `white`. Returns the mesh index and its triangle count."""
    h = size / 2
    faces = [((h, -h, h), (0, 0, -size), (0, size, 0)),     # +X
             ((-h, -h, -h), (0, 0, size), (0, size, 0)),    # −X
             ((-h, h, h), (size, 0, 0), (0, 0, -size)),     # +Y
             ((-h, -h, -h), (size, 0, 0), (0, 0, size)),    # −Y
             ((-h, -h, h), (size, 0, 0), (0, size, 0)),     # +Z
             ((h, -h, -h), (-size, 0, 0), (0, size, 0))]    # −Z
    prims, tris = [], 0
    for (c, eu, ev), mat in zip(faces, face_mats):
        coloured, plain = [], []
        for i in range(n):
            for j in range(n):
                corner = tuple(c[k] + eu[k] * i / n + ev[k] * j / n for k in range(3))
                sq = quad(corner, tuple(e / n for e in eu), tuple(e / n for e in ev))
                (coloured if (i + j) % 2 == 0 else plain).append(sq)
        for geo, m in ((merge(*coloured), mat), (merge(*plain), white)):
            prims.append(b.add_primitive(geo, m))
            tris += triangle_count(geo)
    return b.add_mesh(name, primitives=prims), tris


def emitter(b, name, temperature, scale):
    """Pure blackbody emitter (reflectance 0): what it looks like depends only on its Doppler
    factor D (a blackbody of temperature D·T, radiance × D⁴), not on how it is lit."""
    return b.add_material(name, base_color=(0, 0, 0, 1),
                          terrell={"bsdf": "lambert", "reflectance": 0.0,
                                   "emission": {"blackbody": temperature, "scale": scale}})


def unshifted_velocity(q, camera, speed):
    """Velocity of magnitude `speed` in the XZ plane, moving right (+X) and towards a camera
    on +Z, tilted so that the Doppler factor D = 1/(γ (1 + β·d)) of a body seen at q is 1:
    β·d = 1/γ − 1, d the unit camera ray to q. (Moving purely across the line of sight,
    D = 1/γ = 0.44 at β = 0.9 and the body would look dim and red.)"""
    d = [q[i] - camera[i] for i in range(3)]
    n = math.sqrt(sum(c * c for c in d))
    target = (math.sqrt(1 - speed ** 2) - 1) / speed       # u·d for the unit direction u
    rho, phi = math.hypot(d[0], d[2]) / n, math.atan2(d[2], d[0])
    for sign in (1, -1):                                   # d_x cos a + d_z sin a = target
        a = phi + sign * math.acos(target / rho)
        if math.cos(a) > 0:
            return [round(speed * math.cos(a), 4), 0.0, round(speed * math.sin(a), 4)]
    raise ValueError("no such velocity")


def penrose_sphere(static=False):
    """A checkered sphere crossing the view at β = 0.9 beside a static twin.

    Its outline stays a circle (Penrose–Terrell) while it appears rotated by the aberration
    angle: we see the side that trails. Why the spheres glow instead of being lit: a body at
    β = 0.9 is lit in its rest frame from ahead (aberration brings every static source
    forward), and it is the hemisphere behind it that the camera sees, so a lit sphere would
    show a black disc with a bright rim. A pure blackbody emitter looks like a blackbody of
    temperature D·T, so the velocity is tilted towards the camera just enough (β·d = 1/γ − 1
    at the sphere, d the camera ray) that D = 1 at its centre: the same colour and brightness
    as the static twin, and only the geometry (circle, rotation) differs.
    `static`: the moving sphere at rest where it is seen (the c → ∞ picture), for comparison."""
    b = GltfBuilder()
    cam = (0.0, 1.5, 7.0)
    r = 1.2
    q_moving = (-1.5, r + 0.05, 0.0)          # where the moving sphere is seen at t_c = 0
    beta = unshifted_velocity(q_moving, cam, 0.9)

    floor, _ = checker_floor(b, "Floor", 30, 24, 1.0, (0.55, 0.38))
    wall = lambert(b, "Backdrop", value=0.6)
    mats = [emitter(b, "GlowWhite", 6500, 0.85), emitter(b, "GlowDim", 6500, 0.12),
            emitter(b, "GlowWarm", 1900, 2.0), emitter(b, "GlowCool", 12000, 1.0)]
    ball, _ = checker_sphere(b, "Sphere", r, mats)
    b.add_node("Floor", mesh=floor)
    b.add_node("Backdrop", mesh=b.add_mesh("Backdrop", quad((-15, 0, -6), (30, 0, 0), (0, 10, 0)), wall))
    if static:
        b.add_node("MovingSphere", mesh=ball, translation=list(q_moving))
    else:
        b.add_node("MovingSphere", mesh=ball, translation=seen_at(q_moving, beta, cam),
                   velocity=beta)
    b.add_node("StaticSphere", mesh=ball, translation=[1.5, r + 0.05, 0.0])
    b.add_node("Lamp", light=b.add_light("Lamp", "point", spectrum={"cie": "D65", "scale": 40.0}),
               translation=[-1.0, 6.0, 5.0])
    camera = b.add_camera("Camera", yfov=0.6, aspect=16 / 9)
    b.add_node("Camera", camera=camera, **look_at(cam, (0.0, 1.1, 0)))
    b.set_scene(camera="Camera", environment={"cie": "D65", "scale": 0.3})
    return b


# ---------------------------------------------------------------------------------------
# loader test data

S2 = 1 / math.sqrt(2)
TRI = {"positions": [(0, 0, 0), (1, 0, 0), (0, 1, 0)],
       "normals": [(S2, 0, S2)] * 3, "uvs": [(0, 0), (1, 0), (0, 1)], "indices": [0, 1, 2]}


def loader_hierarchy():
    """Known values for tests/test_loader.cpp (keep in sync)."""
    b = GltfBuilder()
    paint = b.add_material("Paint", terrell={"bsdf": "lambert",
                                             "reflectance": {"table": [[400, 0.2], [700, 0.8]]}})
    lamp = b.add_material("Lamp", terrell={"emission": {"blackbody": 5000, "scale": 2}})
    glass = b.add_material("Glass", terrell={"bsdf": "glass"})
    mirror = b.add_material("Mirror", terrell={"bsdf": "mirror", "reflectance": 0.9,
                                               "ior": 1.7, "sparkle": 1})
    plain = b.add_material("Plain", base_color=(0.5, 0.25, 0.125, 1), metallic=0.3,
                           roughness=0.4, emissive=(1, 0.5, 0), emissive_strength=3.0,
                           ior=1.4, transmission=0.5, double_sided=True)
    tri = b.add_mesh("Tri", TRI, paint)
    tri_lamp = b.add_mesh("TriLamp", TRI, lamp)
    tri_glass = b.add_mesh("TriGlass", TRI, glass)
    tri_mirror = b.add_mesh("TriMirror", TRI, mirror)
    tri_plain = b.add_mesh("TriPlain", TRI, plain)

    wheel = b.add_node("Wheel", mesh=tri_lamp, translation=[0, 1, 0],
                       rotation=quat_axis_angle((0, 0, 1), math.pi / 2), scale=[2, 2, 2])
    pennant = b.add_node("Pennant", mesh=tri_glass)
    flag = b.add_node("Flag", mesh=tri_mirror, velocity=[0, 0.3, 0], children=[pennant])
    car = b.add_node("Car", mesh=tri, translation=[1, 2, 3], velocity=[0.5, 0, 0],
                     children=[wheel, flag])
    static = b.add_node("Static", mesh=tri_plain,
                        matrix=[2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -5, 1],
                        extras={"colour": "red"})
    mirrored = b.add_node("Mirrored", mesh=tri, scale=[-1, 1, 1])
    cam = b.add_camera("MainCam", yfov=0.7, aspect=1.5)
    camera = b.add_node("Camera", camera=cam, translation=[0, 1, 5])
    ortho = b.add_node(None, camera=b.add_camera("OrthoCam", ortho=(2, 1)),
                       translation=[0, 10, 0],
                       rotation=quat_axis_angle((1, 0, 0), -math.pi / 2))
    point = b.add_node("Lamp", light=b.add_light("PointLight", "point", color=(1, 1, 1),
                                                 intensity=5.0, range_=10.0),
                       translation=[0, 3, 0])
    spot = b.add_node("Spot", light=b.add_light("SpotLight", "spot", intensity=2.0, inner=0.2,
                                                outer=0.5, spectrum={"blackbody": 3000}),
                      translation=[2, 3, 0], rotation=quat_axis_angle((1, 0, 0), -math.pi / 2))
    b.set_scene([car, static, mirrored, camera, ortho, point, spot], camera="Camera",
                environment={"blackbody": 6000, "scale": 0.25}, extras={"note": "x"})
    b.gltf["scenes"][0]["extras"]["terrell"]["bogus"] = 1
    return b


def png_rgb(width, height, pixels):
    """Uncompressed-filter PNG (8-bit RGB) from a flat list of (r, g, b) tuples."""
    import zlib
    raw = b"".join(b"\0" + bytes(c for px in pixels[y * width:(y + 1) * width] for c in px)
                   for y in range(height))

    def chunk(tag, data):
        return (struct.pack(">I", len(data)) + tag + data +
                struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def loader_texture(uri=None):
    """A 2x2 RGB texture (data: URI unless `uri`) with a CLAMP/NEAREST sampler."""
    import base64
    b = GltfBuilder()
    m = b.add_material("Textured")
    b.add_node("Quad", mesh=b.add_mesh("Quad", TRI, m))
    b.set_scene()
    g = b.to_dict()
    png = png_rgb(2, 2, [(255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 255)])
    g["images"] = [{"uri": uri or "data:image/png;base64," + base64.b64encode(png).decode()}]
    g["samplers"] = [{"magFilter": 9728, "wrapS": 33071, "wrapT": 33648}]
    g["textures"] = [{"source": 0, "sampler": 0}]
    g["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {"index": 0}
    return g


def loader_sparse():
    """POSITION without bufferView (zeros) plus a sparse substitution of vertices 1 and 2."""
    b = GltfBuilder()
    idx = b.add_accessor([1, 2], "SCALAR", UNSIGNED_SHORT, target=None)
    val = b.add_accessor([(1, 0, 0), (0, 1, 0)], "VEC3", target=None)
    g = b.to_dict()
    g["accessors"] = [{"componentType": FLOAT, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0],
                       "sparse": {"count": 2,
                                  "indices": {"bufferView": g["accessors"][idx]["bufferView"],
                                              "componentType": UNSIGNED_SHORT},
                                  "values": {"bufferView": g["accessors"][val]["bufferView"]}}}]
    g["meshes"] = [{"name": "Sparse", "primitives": [{"attributes": {"POSITION": 0}}]}]
    g["nodes"] = [{"name": "Sparse", "mesh": 0}]
    g["scenes"] = [{"nodes": [0]}]
    return g


def tiny(velocity=None, material_terrell=None, light=False, camera=True):
    """One triangle under node "Car"; optional extras for the bad-file cases."""
    b = GltfBuilder()
    mat = b.add_material("Paint", terrell=material_terrell) if material_terrell else None
    b.add_node("Car", mesh=b.add_mesh("Tri", TRI, mat), velocity=velocity)
    if light:
        lamp = b.add_node("Headlight", light=b.add_light("Headlight", "point"),
                          translation=[0, 0, 1])
        b.add_child(0, lamp)
    if camera:
        b.add_node("Camera", camera=b.add_camera("Camera"), translation=[0, 0, 3])
    b.set_scene()
    return b


def write_json(path, g):
    with open(path, "w") as f:
        json.dump(g, f, separators=(",", ":"))
        f.write("\n")


def bad_files(out):
    os.makedirs(out, exist_ok=True)
    for f in os.listdir(out):
        os.remove(os.path.join(out, f))

    def mutate(name, fn, base=None):
        g = (base or tiny()).to_dict()
        fn(g)
        write_json(os.path.join(out, name), g)

    mutate("missing_buffer.gltf", lambda g: g["buffers"][0].update(uri="missing.bin"))
    mutate("external_buffer.gltf", lambda g: g["buffers"][0].update(uri="../x.bin"))
    mutate("absolute_buffer.gltf", lambda g: g["buffers"][0].update(uri="/etc/hostname"))
    mutate("network_buffer.gltf",
           lambda g: g["buffers"][0].update(uri="https://example.com/x.bin"))
    mutate("accessor_past_end.gltf", lambda g: g["accessors"][0].update(count=1000))
    mutate("bufferview_past_end.gltf", lambda g: g["bufferViews"][0].update(byteLength=4096))

    def bad_index(g):
        # indices are the last bufferView (3 × uint16): rewrite them as 0, 1, 7
        import base64
        buf = bytearray(base64.b64decode(g["buffers"][0]["uri"].split(",", 1)[1]))
        view = g["bufferViews"][g["accessors"][3]["bufferView"]]
        struct.pack_into("<3H", buf, view["byteOffset"], 0, 1, 7)
        g["buffers"][0]["uri"] = ("data:application/octet-stream;base64," +
                                  base64.b64encode(bytes(buf)).decode())
    mutate("index_out_of_range.gltf", bad_index)

    def nan_position(g):
        import base64
        buf = bytearray(base64.b64decode(g["buffers"][0]["uri"].split(",", 1)[1]))
        struct.pack_into("<f", buf, 4 * 4, float("nan"))  # vertex 1, y
        g["buffers"][0]["uri"] = ("data:application/octet-stream;base64," +
                                  base64.b64encode(bytes(buf)).decode())
    mutate("nan_position.gltf", nan_position)

    write_json(os.path.join(out, "beta_one.gltf"), tiny(velocity=[1, 0, 0]).to_dict())
    write_json(os.path.join(out, "beta_large.gltf"), tiny(velocity=[0.6, 0.6, 0.6]).to_dict())
    write_json(os.path.join(out, "velocity_short.gltf"), tiny(velocity=[0.1, 0.2]).to_dict())
    write_json(os.path.join(out, "velocity_nan_string.gltf"),
               tiny(velocity=["NaN", 0, 0]).to_dict())
    # JSON has no infinity: 1e999 overflows to inf in the parser.
    g = tiny(velocity=[0.5, 0, 0]).to_dict()
    text = json.dumps(g, separators=(",", ":")).replace('"velocity":[0.5,0,0]',
                                                         '"velocity":[1e999,0,0]')
    with open(os.path.join(out, "velocity_inf.gltf"), "w") as f:
        f.write(text + "\n")
    write_json(os.path.join(out, "unknown_bsdf.gltf"),
               tiny(material_terrell={"bsdf": "plastic"}).to_dict())
    write_json(os.path.join(out, "negative_temperature.gltf"),
               tiny(material_terrell={"emission": {"blackbody": -100}}).to_dict())
    write_json(os.path.join(out, "bad_rgb.gltf"),
               tiny(material_terrell={"reflectance": {"rgb": [0.5, -0.2, 0.1]}}).to_dict())
    write_json(os.path.join(out, "rgb_short.gltf"),
               tiny(material_terrell={"reflectance": {"rgb": [0.5, 0.2]}}).to_dict())
    write_json(os.path.join(out, "table_descending.gltf"),
               tiny(material_terrell={"reflectance": {"table": [[700, 0.5], [400, 0.2]]}}).to_dict())
    write_json(os.path.join(out, "spectrum_file_outside.gltf"),
               tiny(material_terrell={"reflectance": {"file": "../secret.csv"}}).to_dict())
    write_json(os.path.join(out, "light_on_moving_node.gltf"),
               tiny(velocity=[0.5, 0, 0], light=True).to_dict())
    # light indices that name no light: tinygltf's int would truncate 0.5 to 0, and 1e300 has
    # no int at all
    for name, index in (("light_index_huge.gltf", 1e300), ("light_index_fraction.gltf", 0.5)):
        mutate(name, lambda g, k=index: g["nodes"][1]["extensions"]["KHR_lights_punctual"]
               .update(light=k), base=tiny(light=True))

    def unknown_camera(g):
        g["scenes"][0]["extras"] = {"terrell": {"camera": "Nope"}}
    mutate("unknown_camera.gltf", unknown_camera)

    # deeper than the loader's nesting limit (a stack-overflow guard)
    text = json.dumps(tiny(velocity=[0.5, 0, 0]).to_dict(), separators=(",", ":"))
    text = text.replace('"velocity":[0.5,0,0]', '"velocity":[0.5,0,0],"deep":' + "[" * 300 + "]" * 300)
    with open(os.path.join(out, "deep_nesting.gltf"), "w") as f:
        f.write(text + "\n")

    glb = tiny().to_glb()
    with open(os.path.join(out, "truncated.glb"), "wb") as f:
        f.write(glb[: len(glb) // 2])
    with open(os.path.join(out, "not_gltf.gltf"), "w") as f:
        f.write("This is not a glTF file.\n")
    open(os.path.join(out, "empty.gltf"), "w").close()
    write_json(os.path.join(out, "missing_image.gltf"), loader_texture(uri="nothere.png"))



def glow(b, name, rgb, scale=1.0):
    """Pure emitter with an RGB-upsampled spectrum (D65-based, zero outside 300-830 nm)."""
    return b.add_material(name, base_color=(0, 0, 0, 1), emissive=tuple(rgb),
                          terrell={"bsdf": "lambert", "reflectance": 0.0,
                                   "emission": {"rgb": list(rgb), "scale": scale}})


def terrell_cube(static=False):
    """A cube with one colour per face passing the camera at β = 0.9 beside its static twin.
    Seen moving, it looks rotated (Terrell): the face that trails (−X, green) turns towards
    the camera and the front face (+Z, white/yellow) is foreshortened, with straight edges
    slightly bowed. As for penrose-sphere, the faces glow (a body at β = 0.9 is lit from ahead
    in its frame, and we see its back) and the velocity is tilted so that D = 1 at its centre;
    the cube is turned about Y so that its own +X axis is the direction of motion."""
    b = GltfBuilder()
    # A long lens from far away: the cube spans only a few degrees, so the Doppler factor
    # varies little across it (D ≈ 0.85 .. 1.2) and the face colours stay readable.
    cam = (0.0, 4.6, 17.0)
    size = 1.6
    q_moving = (-1.45, size / 2 + 0.05, 0.0)
    beta = unshifted_velocity(q_moving, cam, 0.9)
    heading = math.atan2(beta[2], beta[0])            # +X of the cube along β
    turn = quat_axis_angle((0, 1, 0), -heading)
    floor, _ = checker_floor(b, "Floor", 30, 24, 1.0, (0.55, 0.38))
    wall = lambert(b, "Backdrop", value=0.6)
    white = glow(b, "GlowWhite", (0.85, 0.85, 0.85))
    faces = [glow(b, "GlowRed", (0.9, 0.08, 0.05)),      # +X leading
             glow(b, "GlowGreen", (0.1, 0.8, 0.1)),      # −X trailing
             glow(b, "GlowBlue", (0.1, 0.25, 0.95)),     # +Y top
             glow(b, "GlowCyan", (0.05, 0.6, 0.7)),      # −Y bottom
             glow(b, "GlowYellow", (0.9, 0.7, 0.05)),    # +Z front
             glow(b, "GlowMagenta", (0.75, 0.1, 0.7))]   # −Z back
    cube, _ = checker_cube(b, "Cube", size, faces, white)
    b.add_node("Floor", mesh=floor)
    b.add_node("Backdrop", mesh=b.add_mesh("Backdrop", quad((-15, 0, -6), (30, 0, 0), (0, 10, 0)), wall))
    if static:
        b.add_node("MovingCube", mesh=cube, translation=list(q_moving), rotation=turn)
    else:
        b.add_node("MovingCube", mesh=cube, translation=seen_at(q_moving, beta, cam),
                   rotation=turn, velocity=beta)
    b.add_node("StaticCube", mesh=cube, translation=[1.45, size / 2 + 0.05, 0.0], rotation=turn)
    b.add_node("Lamp", light=b.add_light("Lamp", "point", spectrum={"cie": "D65", "scale": 40.0}),
               translation=[-1.0, 6.0, 5.0])
    camera = b.add_camera("Camera", yfov=0.24, aspect=16 / 9)
    b.add_node("Camera", camera=camera, **look_at(cam, (0.0, 0.85, 0)))
    b.set_scene(camera="Camera", environment={"cie": "D65", "scale": 0.3})
    return b


def arch_flight(static=False):
    """The camera flying through a row of arches on a checkered ground at β = 0.8 (the paper's
    Fig. 7): the arches, the ground, the sky and the sun are at rest in the scene, the camera
    moves (extras.velocity on its node) along the row of arches, 1.7° below its line of sight.

    The camera's translation is its place at world time 0, so the exposure event
    (t_c = 0, (0, 1.6, 0)) is in the middle of the arches as laid out: at that event the camera
    sees the light that left each arch a light-travel time earlier, as the arches are at rest.
    Aberration squeezes the whole forward hemisphere of the scene's frame into a cone of
    half-angle 2·atan(sqrt((1−β)/(1+β))) = 37° about the direction of flight: the arches look
    far away and crowded towards the centre, and the arch just passed (behind the camera in
    the scene's frame, at 143°) is still in view, swept round the frame. Ahead everything is
    blue-shifted and bright (the light the camera sees left the scene at up to 3 λ), the sky
    too, so the sky is a blackbody (defined at all λ) and kept dim: ahead, at D = 3, it is seen
    as a 27,000 K blackbody. The sun, low behind the camera's left shoulder, is aberrated
    forward, and it lights the arches as it would at rest, casting long shadows ahead.
    The same picture with the camera at rest and the whole scene flying at it at −β is
    `--camera-velocity 0,0,0 --velocity World=0,0,0.8` (the sky and the sun then fly with the
    camera: tests/regression's arch-galilean-paper renders it so).
    `static`: the camera at rest."""
    b = GltfBuilder()
    beta = [0.0, 0.0, -0.8]
    cam = (0.0, 1.6, 0.0)
    arch_z = [6.0 - 6.0 * k for k in range(9)]           # rest frame: 6 m behind .. 42 m ahead
    tones = [(0.72, 0.36, 0.22), (0.78, 0.66, 0.46)]     # terracotta / sandstone
    mats = [lambert(b, "ArchA", rgb=tones[0]), lambert(b, "ArchB", rgb=tones[1])]
    arch = box_arch(span=5.0, height=4.8, thickness=0.5, depth=0.8, pillar_width=0.5)
    groups = [[], []]
    for k, z in enumerate(arch_z):
        groups[k % 2].append(transform(arch, translation=(0.0, 0.0, z)))
    prims = [b.add_primitive(merge(*g), m) for g, m in zip(groups, mats)]
    ground = grid_plane(20, 120, 10, 60, 0.0, 2.0)
    ground = transform(ground, translation=(0.0, 0.0, -30.0))
    parts = partition(ground, lambda u, v: (math.floor(u) + math.floor(v)) % 2, 2)
    gmats = [lambert(b, "GroundLight", value=0.6), lambert(b, "GroundDark", value=0.3)]
    prims += [b.add_primitive(g, m) for g, m in zip(parts, gmats)]
    world = b.add_mesh("World", primitives=prims)
    b.add_node("World", mesh=world, translation=[0, 0, 0])
    camera = b.add_camera("Camera", yfov=1.0, aspect=16 / 9)
    b.add_node("Camera", camera=camera, velocity=None if static else beta,
               **look_at(cam, (0.0, 1.9, -10.0)))
    # a low sun behind the camera's left shoulder (at rest in the scene, like the sky)
    sun = b.add_light("Sun", "directional", spectrum={"blackbody": 5800, "scale": 0.25})
    b.add_node("Sun", light=sun, **look_at((-4.0, 3.0, 6.0), (0.0, 0.0, 0.0)))
    b.set_scene(camera="Camera", environment={"blackbody": 9000, "scale": 0.02})
    return b


def disc(radius, segments=32, center=(0, 0, 0)):
    """Flat disc in the XY plane facing +Z (a triangle fan)."""
    cx, cy, cz = center
    pos = [(cx, cy, cz)] + [(cx + radius * math.cos(2 * math.pi * k / segments),
                              cy + radius * math.sin(2 * math.pi * k / segments), cz)
                             for k in range(segments)]
    idx = []
    for k in range(segments):
        idx += [0, 1 + k, 1 + (k + 1) % segments]
    uvs = [(0.5 + (p[0] - cx) / (2 * radius), 0.5 + (p[1] - cy) / (2 * radius)) for p in pos]
    return {"positions": pos, "normals": [(0.0, 0.0, 1.0)] * len(pos), "uvs": uvs,
            "indices": idx}


def car_headlights(static=False):
    """A simple car with two emissive headlights coming down a road towards a camera at the
    roadside at β = 0.6, at dusk (the paper's Fig. 8). The headlights are blackbodies of
    3000 K in the car's frame; ahead of the car (towards the camera) they are seen with
    D ≈ 1.9, as blackbodies of ≈ 5800 K, and their light on the road ahead is beamed forward
    (searchlight effect): the pool of light in front of the car is bluer and far brighter than
    at rest. The approaching car also looks stretched along the road (its rear is seen as it
    was earlier, farther away) and its front lit by a sky it sees blue-shifted.
    The car is ONE node: every part is baked into one rest-frame mesh about one pivot.
    `static`: the car at rest where it is seen."""
    b = GltfBuilder()
    beta = [0.0, 0.0, 0.6]
    cam = (3.4, 1.25, 8.0)
    q_car = (0.0, 0.0, -5.0)              # the car's pivot (ground, mid-car) is seen here
    # constant-reflectance (grey) paint: its colour then comes only from the light and the
    # Doppler shift, not from how an RGB-upsampled reflectance extrapolates into the infrared
    paint = lambert(b, "CarPaint", value=0.35)
    glass = lambert(b, "CabinGlass", value=0.06)
    rubber = lambert(b, "Tyre", value=0.04)
    chrome = lambert(b, "Bumper", value=0.15)
    lamp = b.add_material("Headlight", base_color=(0, 0, 0, 1), emissive=(1.0, 0.7, 0.4),
                          terrell={"bsdf": "lambert", "reflectance": 0.0,
                                   "emission": {"blackbody": 3000, "scale": 50.0}})
    body = merge(box((1.8, 0.62, 4.2), (0, 0.62, 0)),            # y 0.31 .. 0.93
                 box((1.66, 0.1, 3.9), (0, 0.98, 0)))
    cabin = box((1.56, 0.5, 2.1), (0, 1.28, -0.35))
    bumper = merge(box((1.84, 0.16, 0.14), (0, 0.4, 2.13)), box((1.84, 0.16, 0.14), (0, 0.4, -2.13)))
    wheel = cylinder(0.34, 0.24, 32)
    axle_x = quat_axis_angle((0, 0, 1), math.pi / 2)
    wheels = merge(*[transform(wheel, (sx * 0.84, 0.34, sz * 1.38), axle_x)
                     for sx in (-1, 1) for sz in (-1, 1)])
    dip = quat_axis_angle((1, 0, 0), math.radians(15))        # beams dipped 15° to the road
    lights = merge(*[transform(disc(0.13, 24), (sx * 0.6, 0.72, 2.13), dip) for sx in (-1, 1)])
    parts = [(body, paint), (cabin, glass), (bumper, chrome), (wheels, rubber), (lights, lamp)]
    car = b.add_mesh("Car", primitives=[b.add_primitive(g, m) for g, m in parts])

    asphalt = lambert(b, "Asphalt", value=0.12)
    paint_w = lambert(b, "RoadPaint", value=0.7)
    verge = lambert(b, "Verge", rgb=(0.10, 0.16, 0.06))
    b.add_node("Verge", mesh=b.add_mesh("Verge", plane(200, 200, y=-0.002), verge))
    b.add_node("Road", mesh=b.add_mesh("Road", plane(7.0, 200.0), asphalt))
    dashes = merge(*[quad((-0.07, 0.002, z + 1.5), (0.14, 0, 0), (0, 0, -3.0))
                     for z in range(-90, 20, 6)])
    edges = merge(*[quad((sx * 3.2 - 0.06, 0.002, 30.0), (0.12, 0, 0), (0, 0, -130.0))
                    for sx in (-1, 1)])
    b.add_node("Markings", mesh=b.add_mesh("Markings", merge(dashes, edges), paint_w))
    if static:
        b.add_node("Car", mesh=car, translation=list(q_car))
    else:
        b.add_node("Car", mesh=car, translation=seen_at(q_car, beta, cam), velocity=beta)
    camera = b.add_camera("Camera", yfov=0.42, aspect=16 / 9)
    b.add_node("Camera", camera=camera, **look_at(cam, (0.2, 0.6, -4.0)))
    b.set_scene(camera="Camera", environment={"blackbody": 12000, "scale": 0.05})
    return b


def doppler_spheres(static=False, betas=(-0.4, -0.2, 0.0, 0.2, 0.4)):
    """Five identical white spheres (lambert, constant reflectance 0.8) in a row, moving
    along the camera's view axis: β < 0 receding, β > 0 approaching (velocity +Z, towards the
    camera), under a static blackbody lamp straight above the row and a dim sky.
    The lamp's photon arrives in a sphere's frame blue-shifted by γ (it travels across β) and
    leaves towards the camera with D = 1/(γ (1 − β)), so a sphere lit by a blackbody of T
    looks lit by one of T / (1 − β): approaching spheres blue and brighter, receding ones
    red and dimmer: 4600 K .. 10800 K for a 6500 K lamp, radiance at 550 nm × 0.2 .. × 5.
    (A lamp beside the camera would give the radar factor (1 + β)/(1 − β) instead; and at
    β = ±0.6 the range is × 0.09 .. × 14 even from above: no un-tone-mapped exposure shows
    both ends.) Aberration moves the lamp forward in each sphere's frame as well:
    approaching spheres are lit more from the camera's side, receding ones more from behind.
    `static`: all spheres at rest where they are seen."""
    b = GltfBuilder()
    cam = (0.0, 1.5, 9.0)
    r = 0.5
    white = lambert(b, "White", value=0.8)
    ball = b.add_mesh("Sphere", uv_sphere(r, 48, 24), white)
    b.add_node("Floor", mesh=b.add_mesh("Floor", plane(40, 40), lambert(b, "Floor", value=0.35)))
    for k, bz in enumerate(betas):
        q = ((k - (len(betas) - 1) / 2) * 1.4, r + 0.15, 0.0)
        name = "Sphere%+.1f" % bz if bz else "Sphere0"     # e.g. "Sphere-0.4"
        beta = [0.0, 0.0, bz]
        if static or bz == 0:
            b.add_node(name, mesh=ball, translation=list(q))
        else:
            b.add_node(name, mesh=ball, translation=seen_at(q, beta, cam), velocity=beta)
    spot = b.add_light("Lamp", "spot", inner=0.6, outer=0.9,
                       spectrum={"blackbody": 6500, "scale": 30.0})
    b.add_node("Lamp", light=spot, **look_at((0.0, 5.0, 2.0), (0.0, 0.0, 0.0), up=(0, 0, -1)))
    camera = b.add_camera("Camera", yfov=0.42, aspect=16 / 9)
    b.add_node("Camera", camera=camera, **look_at(cam, (0.0, 0.6, 0.0)))
    b.set_scene(camera="Camera", environment={"blackbody": 6500, "scale": 0.02})
    return b


EMBREE_MODELS = "/usr/share/doc/embree3/models"


def cornell_embree():
    """The Cornell box of Embree's tutorial path tracer, from embree-tools' cornell_box.obj (its
    quads, Kd albedos as Lambert reflectances) and cornell_box.ecs (its point light and camera),
    so that `terrell bench` can time terrell against `pathtracer` on the same geometry. None
    when embree-tools is not installed (the committed file stays)."""
    obj = os.path.join(EMBREE_MODELS, "cornell_box.obj")
    if not os.path.exists(obj):
        return None
    albedo = {"white": 1.0, "red": [1, 0, 0], "green": [0, 1, 0], "blue": [0, 0, 1]}
    b = GltfBuilder()
    mats = {k: lambert(b, k.capitalize(), rgb=v) if isinstance(v, list) else lambert(b, k.capitalize(), value=v)
            for k, v in albedo.items()}
    verts, objects, name, material = [], {}, None, None
    for line in open(obj):
        f = line.split()
        if not f:
            continue
        if f[0] == "o":
            name = f[1]
        elif f[0] == "usemtl":
            material = f[1]
        elif f[0] == "v":
            verts.append(tuple(float(x) for x in f[1:4]))
        elif f[0] == "f":
            idx = [int(x) for x in f[1:]]
            idx = [i - 1 if i > 0 else len(verts) + i for i in idx]
            objects.setdefault((name, material), []).append([verts[i] for i in idx])
    for (obj_name, mat), faces in objects.items():
        positions, indices = [], []
        for face in faces:  # a fan per polygon
            base = len(positions)
            positions += face
            for k in range(1, len(face) - 1):
                indices += [base, base + k, base + k + 1]
        geo = {"positions": positions, "normals": None, "uvs": None, "indices": indices}
        b.add_node(obj_name, mesh=b.add_mesh(obj_name, geo, mats[mat]))
    # cornell_box.ecs: -pointlight 213 300 227 100000 100000 100000; -vp 278 273 -800
    # -vi 278 273 0 -vu 0 1 0 -fov 37 (vertical, degrees). Embree's light is an intensity:
    # a flat spectrum of the same number.
    light = b.add_light("Light", "point", intensity=1.0, spectrum=100000.0)
    b.add_node("Light", light=light, translation=[213.0, 300.0, 227.0])
    cam = b.add_camera("Camera", yfov=math.radians(37), aspect=1.0)
    b.add_node("Camera", camera=cam, **look_at((278, 273, -800), (278, 273, 0)))
    b.set_scene(camera="Camera", environment=0.0)
    return b


def bench_sphere():
    """The performance issue's moving-against-static scene, for `make bench`: one sphere of
    65,024 triangles at β = 0.9 across the view on a floor, under a sun and a sky. Its pivot is
    placed so that the camera sees it in front, and the bench's at-rest twin stands there."""
    b = GltfBuilder()
    white = lambert(b, "White", value=0.8)
    grey = lambert(b, "Floor", value=0.3)
    camera = (0.0, 1.0, 6.0)
    beta = [0.9, 0.0, 0.0]
    where = (0.0, 1.0, 0.0)
    b.add_node("Ball", mesh=b.add_mesh("Ball", uv_sphere(0.8, 256, 128), white),
               translation=seen_at(where, beta, camera), velocity=beta)
    b.add_node("Floor", mesh=b.add_mesh("Floor", plane(20, 20), grey))
    b.add_node("Sun", light=b.add_light("Sun", "directional",
                                        spectrum={"blackbody": 5800, "scale": 2}),
               **look_at((3, 6, 4), (0, 0, 0)))
    b.add_node("Camera", camera=b.add_camera("Camera", yfov=0.6, aspect=1.0),
               **look_at(camera, where))
    b.set_scene(camera="Camera", environment={"cie": "D65", "scale": 0.2})
    return b


def starfield(static=False):
    """A flight through the bright stars (stars/bsc5.csv, the Yale Bright Star Catalogue) towards
    Orion's belt (RA 84°, Dec −1.2°), the camera moving along its view. Stars are at rest in the
    scene frame; the camera sees them aberrated towards its direction of motion (cos θ' =
    (cos θ + β)/(1 + β cos θ)), shifted by D = γ(1 + β cos θ) = 1/(γ(1 − β cos θ')) and beamed
    (D³ per unit wavelength): the sky crowds ahead and turns blue there, and what was behind
    spreads out, red and dim. Cameras: "Camera" at β = 0.9 (the default), "Camera099" at 0.99
    and "CameraAtRest", all at the origin with the same view, and "CameraBehind" at 0.9 looking
    back (14 stops darker than ahead). A 90° vertical field of view shows the half of the sky
    ahead at rest, and most of the sky at 0.9. README pictures: --spp 64 --width 640
    --exposure 22.5. `static`: every camera at rest."""
    b = GltfBuilder()
    ra, dec = math.radians(84.0), math.radians(-1.2)
    ahead = (math.cos(dec) * math.cos(ra), math.sin(dec), -math.cos(dec) * math.sin(ra))
    behind = tuple(-a for a in ahead)
    for name, beta, view in (("Camera", 0.9, ahead), ("Camera099", 0.99, ahead),
                             ("CameraAtRest", 0.0, ahead), ("CameraBehind", 0.9, behind)):
        cam = b.add_camera(name, yfov=math.radians(90), aspect=16 / 9)
        velocity = None if static or beta == 0 else [beta * a for a in ahead]
        b.add_node(name, camera=cam, velocity=velocity, **look_at((0, 0, 0), view))
    b.set_scene(camera="Camera", stars={"file": "stars/bsc5.csv", "scale": 1})
    return b


def write_hdr(path, width, height, radiance):
    """A Radiance RGBE (.hdr) file, flat (not run-length encoded): radiance(u, v) -> (r, g, b) at
    texel centres, u, v in [0, 1], v = 0 the top row."""
    out = bytearray(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n" % (height, width))
    for y in range(height):
        for x in range(width):
            rgb = radiance((x + 0.5) / width, (y + 0.5) / height)
            v = max(rgb)
            if v < 1e-32:
                out += bytes(4)
                continue
            m, e = math.frexp(v)
            scale = m * 256.0 / v
            out += bytes([min(255, int(c * scale)) for c in rgb] + [e + 128])
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(out)


def sky_texel(u, v, sun):
    """A clear sky in the lat-long convention of docs/scene-format.md 3 (θ = πv from +Y,
    φ = 2π(u − ½), d = (sin θ cos φ, cos θ, sin θ sin φ)): a blue zenith, a pale horizon, a glow
    about the sun, the sun's disc (3° in radius, about 300 times the sky) and a dark ground."""
    th, ph = math.pi * v, 2 * math.pi * (u - 0.5)
    d = (math.sin(th) * math.cos(ph), math.cos(th), math.sin(th) * math.sin(ph))
    if d[1] <= 0:
        return (0.3, 0.28, 0.25)
    c = max(-1.0, min(1.0, sum(a * b for a, b in zip(d, sun))))
    angle = math.acos(c)
    if angle < math.radians(3.0):
        return (320.0, 300.0, 260.0)
    t = d[1] ** 0.5
    horizon, zenith = (0.62, 0.68, 0.78), (0.12, 0.26, 0.72)
    glow = 1.5 * math.exp(-angle / 0.15)
    return tuple(h + (z - h) * t + glow * g for h, z, g in zip(horizon, zenith, (1.0, 0.8, 0.55)))


def sky_map(static=False):
    """The materials spheres lit by nothing but an equirectangular HDR sky (sky/clear-sky.hdr,
    256 x 128, written here): the sun's disc is a few texels of the map, found by the map's
    luminance importance sampling, and casts sharp shadows; the rest of the sky fills them
    blue. Nothing moves: an RGB sky has no light beyond 830 nm, so a camera flying into it
    would see the blue-shifted infrared as black (README, "Flying the camera"); `static` is
    accepted for the demos' common signature."""
    el, az = math.radians(32.0), math.radians(-125.0)   # the sun: 32° up, ahead and to the left
    sun = (math.cos(el) * math.cos(az), math.sin(el), math.cos(el) * math.sin(az))
    write_hdr(os.path.join(HERE, "sky", "clear-sky.hdr"), 256, 128, lambda u, v: sky_texel(u, v, sun))
    b = GltfBuilder()
    ground = lambert(b, "Ground", rgb=(0.6, 0.6, 0.58))
    red = lambert(b, "RedPaint", rgb=(0.75, 0.12, 0.1))
    mirror, glass, gold = showcase_metals_and_glass(b)
    r = 0.6
    sphere = uv_sphere(r, 64, 32)
    for name, mat, x, z in (("RedSphere", red, -2.1, 0.0), ("MirrorSphere", mirror, -0.7, -0.4),
                            ("GlassSphere", glass, 0.7, 0.3), ("GoldSphere", gold, 2.1, -0.2)):
        b.add_node(name, mesh=b.add_mesh(name, sphere, mat), translation=[x, r, z])
    b.add_node("Ground", mesh=b.add_mesh("Ground", plane(600, 600), ground))
    cam = b.add_camera("Camera", yfov=0.6, aspect=1.5)
    b.add_node("Camera", camera=cam, **look_at((0, 1.6, 6.5), (0, 0.9, 0)))
    b.set_scene(camera="Camera", environment={"image": "sky/clear-sky.hdr", "scale": 1.0})
    return b


DEMOS = {"penrose-sphere": penrose_sphere, "terrell-cube": terrell_cube,
         "arch-flight": arch_flight, "car-headlights": car_headlights,
         "doppler-spheres": doppler_spheres, "starfield": starfield, "sky-map": sky_map}


def main(argv):
    if len(argv) == 2 and argv[0] == "--bench-sphere":
        bench_sphere().write(argv[1])
        return
    if len(argv) == 2 and argv[0] == "--static-twins":
        # c → ∞ comparisons: every moving body at rest where the camera sees it at t_c = 0
        os.makedirs(argv[1], exist_ok=True)
        for name, fn in DEMOS.items():
            fn(static=True).write(os.path.join(argv[1], name + "-static.gltf"))
        return
    os.makedirs(TEST_DATA, exist_ok=True)
    default_scene().write(os.path.join(HERE, "materials.gltf"))
    for name, fn in DEMOS.items():
        fn().write(os.path.join(HERE, name + ".gltf"))
    furnace("lambert").write(os.path.join(TEST_DATA, "furnace_lambert.gltf"))
    furnace("mirror").write(os.path.join(TEST_DATA, "furnace_mirror.gltf"))
    cornell().write(os.path.join(TEST_DATA, "cornell.gltf"))
    photometric_floor().write(os.path.join(TEST_DATA, "photometric_floor.gltf"))
    embree_box = cornell_embree()
    if embree_box:
        embree_box.write(os.path.join(HERE, "cornell-embree.gltf"))
    else:
        print("make_scenes: embree-tools is not installed; data/scenes/cornell-embree.gltf kept")
    h = loader_hierarchy()
    h.write(os.path.join(TEST_DATA, "loader_hierarchy.gltf"))
    h.write_glb(os.path.join(TEST_DATA, "loader_hierarchy.glb"))
    write_json(os.path.join(TEST_DATA, "loader_texture.gltf"), loader_texture())
    write_json(os.path.join(TEST_DATA, "loader_sparse.gltf"), loader_sparse())
    bad_files(os.path.join(TEST_DATA, "bad"))


if __name__ == "__main__":
    main(sys.argv[1:])
