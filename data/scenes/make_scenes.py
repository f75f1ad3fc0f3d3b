#!/usr/bin/env python3
"""Builds the shipped scenes and the loader's test data with gltf_builder.py.

    python3 data/scenes/make_scenes.py        (from anywhere; paths are relative to the repo)

Writes
    data/scenes/default.gltf              newcomer's static scene (lambert, mirror, glass, gold,
                                          blackbody area light, sky, camera "Camera")
    tests/data/furnace_lambert.gltf       closed lambert sphere (0.8) in a uniform sky of 1
    tests/data/furnace_mirror.gltf        the same sphere as a perfect mirror
    tests/data/cornell.gltf               tiny Cornell-like box: emissive ceiling quad + point light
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
from gltf_builder import (FLOAT, UNSIGNED_SHORT, GltfBuilder, box, cylinder, grid_plane,  # noqa: E402
                          half_torus, look_at, merge, partition, plane, quad, quat_axis_angle,
                          transform, triangle_count, uv_sphere)

REPO = os.path.normpath(os.path.join(HERE, "..", ".."))
TEST_DATA = os.path.join(REPO, "tests", "data")


def lambert(b, name, rgb=None, value=None):
    refl = {"rgb": list(rgb)} if rgb is not None else value
    return b.add_material(name, base_color=tuple(rgb or (value, value, value)) + (1,),
                          terrell={"bsdf": "lambert", "reflectance": refl})


# ---------------------------------------------------------------------------------------

def default_scene():
    b = GltfBuilder()
    ground = lambert(b, "Ground", rgb=(0.6, 0.6, 0.58))
    red = lambert(b, "RedPaint", rgb=(0.75, 0.12, 0.1))
    blue = lambert(b, "BluePaint", rgb=(0.1, 0.25, 0.7))
    mirror = b.add_material("Mirror", base_color=(0.95, 0.95, 0.95, 1), metallic=1.0,
                            roughness=0.0, terrell={"bsdf": "mirror", "reflectance": 0.95})
    glass = b.add_material("Glass", roughness=0.0, transmission=1.0, ior=1.5168,
                           terrell={"bsdf": "glass", "ior": "BK7"})
    gold = b.add_material("Gold", base_color=(1.0, 0.766, 0.336, 1), metallic=1.0,
                          roughness=0.25)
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
    light = b.add_light("Bulb", "point", color=(1.0, 0.9, 0.8), intensity=0.5)
    b.add_node("Bulb", light=light, translation=[0.0, 1.6, 0.4])
    cam = b.add_camera("Camera", yfov=0.7, aspect=1.0)
    b.add_node("Camera", camera=cam, **look_at((0, 1, 3.6), (0, 1, 0)))
    b.set_scene(camera="Camera", environment=0.0)
    return b


# ---------------------------------------------------------------------------------------
# demo scenes (relativistic effects; see shared/physics.md 2 for the authoring convention)
#
# A moving node's mesh is its rest-frame shape and its pivot p0 is where it is at world time
# t = 0, moving as p0 + β t. The camera at time t_c sees a point where it was at t_c − s,
# s = its distance then, so a body whose pivot event should be SEEN at q is given
#     p0 = q − β (t_c − |q − camera|)                                     (seen_at below)
# which is exact for the pivot itself: the light that the pivot emits at q at time
# t_c − |q − camera| reaches the camera at t_c, from the direction of q.
# Rigid bodies made of several parts are ONE node (parts baked with transform()): every
# node's pivot is placed separately (world offsets at t = 0, not rest-frame offsets), so
# offset children of a moving node would not stay glued to their parent's rest shape.

def seen_at(q, beta, camera, t_c=0.0):
    """Pivot p0 of a body moving with `beta` whose pivot is seen at q from `camera` at t_c."""
    s = math.dist(q, camera)
    return [q[i] - beta[i] * (t_c - s) for i in range(3)]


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
    # unit velocity in the XZ plane with u·d = (1/γ − 1)/β, d the camera ray to q_moving
    beta_mag = 0.9
    d = [q_moving[i] - cam[i] for i in range(3)]
    dn = math.sqrt(sum(c * c for c in d))
    d = [c / dn for c in d]
    target = (math.sqrt(1 - beta_mag ** 2) - 1) / beta_mag
    # solve d_x cos a + d_z sin a = target for the angle a of u = (cos a, 0, sin a)
    rho, phi = math.hypot(d[0], d[2]), math.atan2(d[2], d[0])
    a = phi + math.acos(target / rho)
    beta = [beta_mag * math.cos(a), 0.0, beta_mag * math.sin(a)]
    if beta[0] < 0:
        a = phi - math.acos(target / rho)
        beta = [beta_mag * math.cos(a), 0.0, beta_mag * math.sin(a)]
    beta = [round(c, 4) for c in beta]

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


DEMOS = {"penrose-sphere": penrose_sphere}


def main():
    os.makedirs(TEST_DATA, exist_ok=True)
    default_scene().write(os.path.join(HERE, "default.gltf"))
    for name, fn in DEMOS.items():
        fn().write(os.path.join(HERE, name + ".gltf"))
    furnace("lambert").write(os.path.join(TEST_DATA, "furnace_lambert.gltf"))
    furnace("mirror").write(os.path.join(TEST_DATA, "furnace_mirror.gltf"))
    cornell().write(os.path.join(TEST_DATA, "cornell.gltf"))
    h = loader_hierarchy()
    h.write(os.path.join(TEST_DATA, "loader_hierarchy.gltf"))
    h.write_glb(os.path.join(TEST_DATA, "loader_hierarchy.glb"))
    write_json(os.path.join(TEST_DATA, "loader_texture.gltf"), loader_texture())
    write_json(os.path.join(TEST_DATA, "loader_sparse.gltf"), loader_sparse())
    bad_files(os.path.join(TEST_DATA, "bad"))


if __name__ == "__main__":
    main()
