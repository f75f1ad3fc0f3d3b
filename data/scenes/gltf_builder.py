"""Minimal glTF 2.0 writer for terrell scenes (Python 3 standard library only).

Writes a .gltf with one embedded base64 ``data:`` buffer (or a .glb). Everything relativistic
or spectral goes into ``extras`` exactly as docs/scene-format.md defines:

    node extras:      {"velocity": [bx, by, bz]}
    material extras:  {"terrell": {"bsdf": ..., "energy": ..., "reflectance": ..., "emission": ..., "ior": ...}}
    light extras:     {"terrell": {"spectrum": ...}}
    scene extras:     {"terrell": {"environment": ..., "camera": "NodeName", "stars": {...}}}

Example::

    b = GltfBuilder()
    m = b.add_material("Red", terrell={"bsdf": "lambert", "reflectance": {"rgb": [0.8, 0.1, 0.1]}})
    mesh = b.add_mesh("Ball", uv_sphere(0.5), material=m)
    b.add_node("Ball", mesh=mesh, translation=[0, 0.5, 0], velocity=[0.5, 0, 0])
    cam = b.add_camera("Camera", yfov=0.8)
    b.add_node("Camera", camera=cam, **look_at([0, 1, 4], [0, 0.5, 0]))
    b.set_scene(camera="Camera", environment=1.0)
    b.write("ball.gltf")

Primitive helpers (uv_sphere, box, plane, grid_plane, quad, cylinder, half_torus, box_arch)
return a dict with "positions", "normals", "uvs" (lists of tuples) and "indices" (flat list,
CCW triangles); transform() bakes a TRS into a copy, partition() splits one by uv (checkers,
bands) into one mesh per material.
"""

import base64
import json
import math
import struct

FLOAT = 5126
UNSIGNED_SHORT = 5123
UNSIGNED_INT = 5125
ARRAY_BUFFER = 34962
ELEMENT_ARRAY_BUFFER = 34963


# ---------------------------------------------------------------------------------------
# small vector helpers

def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _norm(a):
    n = math.sqrt(a[0] ** 2 + a[1] ** 2 + a[2] ** 2)
    return (a[0] / n, a[1] / n, a[2] / n)


def quat_from_axes(right, up, back):
    """Quaternion [x, y, z, w] of the rotation whose columns are right, up, back (= +Z)."""
    m00, m10, m20 = right
    m01, m11, m21 = up
    m02, m12, m22 = back
    tr = m00 + m11 + m22
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        w, x, y, z = 0.25 * s, (m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s
    elif m00 > m11 and m00 > m22:
        s = math.sqrt(1.0 + m00 - m11 - m22) * 2
        w, x, y, z = (m21 - m12) / s, 0.25 * s, (m01 + m10) / s, (m02 + m20) / s
    elif m11 > m22:
        s = math.sqrt(1.0 + m11 - m00 - m22) * 2
        w, x, y, z = (m02 - m20) / s, (m01 + m10) / s, 0.25 * s, (m12 + m21) / s
    else:
        s = math.sqrt(1.0 + m22 - m00 - m11) * 2
        w, x, y, z = (m10 - m01) / s, (m02 + m20) / s, (m12 + m21) / s, 0.25 * s
    return [x, y, z, w]


def quat_axis_angle(axis, angle):
    ax = _norm(axis)
    s = math.sin(angle / 2)
    return [ax[0] * s, ax[1] * s, ax[2] * s, math.cos(angle / 2)]


def look_at(eye, target, up=(0, 1, 0)):
    """Node TRS for a camera or light at `eye` whose -Z points at `target`.
    Returns {"translation": ..., "rotation": ...} to pass as add_node(**look_at(...))."""
    back = _norm(_sub(eye, target))  # +Z points away from the target
    right = _norm(_cross(up, back))
    true_up = _cross(back, right)
    return {"translation": list(eye), "rotation": quat_from_axes(right, true_up, back)}


# ---------------------------------------------------------------------------------------
# primitives (CCW when seen from outside, glTF convention)

def seen_at(q, beta, camera, t_c=0.0):
    """Pivot p0 at world time 0 of a body moving with `beta` (fractions of c) whose pivot the
    camera at `camera`, at camera time t_c, sees at q: p0 = q − β (t_c − |q − camera|), exact
    for the pivot (its light leaves q at t_c − |q − camera| and reaches the camera at t_c).
    Lengths in metres, times in metres of light travel (c = 1)."""
    s = math.dist(q, camera)
    return [q[i] - beta[i] * (t_c - s) for i in range(3)]


def _mesh(positions, normals, uvs, indices):
    return {"positions": positions, "normals": normals, "uvs": uvs, "indices": indices}


def uv_sphere(radius=1.0, segments=64, rings=32, center=(0, 0, 0)):
    """Sphere with smooth normals; `segments` around, `rings` from pole to pole."""
    pos, nor, uv, idx = [], [], [], []
    for r in range(rings + 1):
        v = r / rings
        theta = v * math.pi
        for s in range(segments + 1):
            u = s / segments
            phi = u * 2 * math.pi
            n = (math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi))
            nor.append(n)
            pos.append((center[0] + radius * n[0], center[1] + radius * n[1],
                        center[2] + radius * n[2]))
            uv.append((u, v))
    w = segments + 1
    for r in range(rings):
        for s in range(segments):
            a, b = r * w + s, r * w + s + 1
            c, d = (r + 1) * w + s, (r + 1) * w + s + 1
            if r != 0:
                idx += [a, c, b]
            if r != rings - 1:
                idx += [b, c, d]
    return _mesh(pos, nor, uv, idx)


def quad(corner, edge_u, edge_v):
    """Parallelogram corner, corner+edge_u, corner+edge_u+edge_v, corner+edge_v; its normal
    is edge_u × edge_v (counter-clockwise seen from that side)."""
    n = _norm(_cross(edge_u, edge_v))
    c = corner
    p = [c, tuple(c[i] + edge_u[i] for i in range(3)),
         tuple(c[i] + edge_u[i] + edge_v[i] for i in range(3)), tuple(c[i] + edge_v[i] for i in range(3))]
    return _mesh(p, [n] * 4, [(0, 0), (1, 0), (1, 1), (0, 1)], [0, 1, 2, 0, 2, 3])


def plane(width=1.0, depth=1.0, y=0.0, facing_down=False):
    """Horizontal rectangle centred on the Y axis at height y, normal +Y (or -Y)."""
    if facing_down:
        return quad((-width / 2, y, -depth / 2), (width, 0, 0), (0, 0, depth))
    return quad((-width / 2, y, depth / 2), (width, 0, 0), (0, 0, -depth))


def merge(*meshes):
    out = _mesh([], [], [], [])
    for m in meshes:
        base = len(out["positions"])
        out["positions"] += list(m["positions"])
        out["normals"] += list(m["normals"])
        out["uvs"] += list(m["uvs"])
        out["indices"] += [base + i for i in m["indices"]]
    return out


def box(size=(1, 1, 1), center=(0, 0, 0)):
    """Axis-aligned box with flat normals (24 vertices)."""
    hx, hy, hz = size[0] / 2, size[1] / 2, size[2] / 2
    cx, cy, cz = center
    faces = [
        ((cx + hx, cy - hy, cz + hz), (0, 0, -2 * hz), (0, 2 * hy, 0)),   # +X
        ((cx - hx, cy - hy, cz - hz), (0, 0, 2 * hz), (0, 2 * hy, 0)),    # -X
        ((cx - hx, cy + hy, cz + hz), (2 * hx, 0, 0), (0, 0, -2 * hz)),   # +Y
        ((cx - hx, cy - hy, cz - hz), (2 * hx, 0, 0), (0, 0, 2 * hz)),    # -Y
        ((cx - hx, cy - hy, cz + hz), (2 * hx, 0, 0), (0, 2 * hy, 0)),    # +Z
        ((cx + hx, cy - hy, cz - hz), (-2 * hx, 0, 0), (0, 2 * hy, 0)),   # -Z
    ]
    return merge(*[quad(*f) for f in faces])


def cylinder(radius=0.5, height=1.0, segments=48, caps=True, center=(0, 0, 0)):
    """Cylinder along Y, smooth sides, flat caps."""
    cx, cy, cz = center
    pos, nor, uv, idx = [], [], [], []
    for s in range(segments + 1):
        phi = 2 * math.pi * s / segments
        n = (math.cos(phi), 0.0, -math.sin(phi))
        for k, y in enumerate((-height / 2, height / 2)):
            pos.append((cx + radius * n[0], cy + y, cz + radius * n[2]))
            nor.append(n)
            uv.append((s / segments, k))
    for s in range(segments):
        a, b, c, d = 2 * s, 2 * s + 1, 2 * s + 2, 2 * s + 3
        idx += [a, c, b, b, c, d]
    side = _mesh(pos, nor, uv, idx)
    if not caps:
        return side
    parts = [side]
    for sign in (1, -1):
        p = [(cx, cy + sign * height / 2, cz)]
        for s in range(segments):
            phi = 2 * math.pi * s / segments
            p.append((cx + radius * math.cos(phi), cy + sign * height / 2, cz - radius * math.sin(phi)))
        i = []
        for s in range(segments):
            a, b = 1 + s, 1 + (s + 1) % segments
            i += [0, a, b] if sign > 0 else [0, b, a]
        parts.append(_mesh(p, [(0, sign, 0)] * len(p),
                           [(0.5 + (q[0] - cx) / (2 * radius), 0.5 + (q[2] - cz) / (2 * radius)) for q in p], i))
    return merge(*parts)


def half_torus(major=1.0, minor=0.2, segments=48, sides=24, caps=True):
    """Arch: half a torus standing in the XY plane (feet at y = 0, x = ±major), closed with
    flat end caps so it is a solid."""
    pos, nor, uv, idx = [], [], [], []
    for s in range(segments + 1):
        a = math.pi * s / segments           # 0 .. pi, from +X over the top to -X
        ca, sa = math.cos(a), math.sin(a)
        for t in range(sides + 1):
            b = 2 * math.pi * t / sides
            n = (math.cos(b) * ca, math.cos(b) * sa, math.sin(b))
            pos.append((major * ca + minor * n[0], major * sa + minor * n[1], minor * n[2]))
            nor.append(n)
            uv.append((s / segments, t / sides))
    w = sides + 1
    for s in range(segments):
        for t in range(sides):
            i0, i1 = s * w + t, s * w + t + 1
            j0, j1 = (s + 1) * w + t, (s + 1) * w + t + 1
            idx += [i0, j0, i1, i1, j0, j1]
    ring = _mesh(pos, nor, uv, idx)
    if not caps:
        return ring
    parts = [ring]
    for x0 in (major, -major):
        # flat disc at y = 0 closing each foot, facing down (-Y)
        p = [(x0, 0.0, 0.0)]
        for t in range(sides):
            b = 2 * math.pi * t / sides
            p.append((x0 + minor * math.cos(b), 0.0, minor * math.sin(b)))
        i = []
        for t in range(sides):
            a, c = 1 + t, 1 + (t + 1) % sides
            n = _cross(_sub(p[a], p[0]), _sub(p[c], p[0]))
            i += [0, a, c] if n[1] < 0 else [0, c, a]
        parts.append(_mesh(p, [(0, -1, 0)] * len(p), [(0.5, 0.5)] * len(p), i))
    return merge(*parts)


def box_arch(span=2.0, height=2.0, thickness=0.3, depth=0.5, pillar_width=0.3, segments=24):
    """Box-section arch in the XY plane: two rectangular pillars and a semicircular vault of
    rectangular cross-section (flat normals). Feet at y = 0, centred on x = 0."""
    parts = []
    r_in = span / 2
    r_out = r_in + thickness
    spring = max(height - r_out, 0.0)  # pillar height up to the springing line
    if spring > 0:
        for sx in (-1, 1):
            cx = sx * (r_in + thickness / 2)
            parts.append(box((thickness, spring, depth), (cx, spring / 2, 0)))
    hz = depth / 2
    for s in range(segments):
        a0, a1 = math.pi * s / segments, math.pi * (s + 1) / segments
        p = lambda r, a, z: (r * math.cos(a), spring + r * math.sin(a), z)
        # outer, inner, front, back faces of the voussoir
        parts.append(quad(p(r_out, a0, hz), _sub(p(r_out, a0, -hz), p(r_out, a0, hz)),
                          _sub(p(r_out, a1, hz), p(r_out, a0, hz))))
        parts.append(quad(p(r_in, a0, -hz), _sub(p(r_in, a0, hz), p(r_in, a0, -hz)),
                          _sub(p(r_in, a1, -hz), p(r_in, a0, -hz))))
        front = _mesh([p(r_in, a0, hz), p(r_out, a0, hz), p(r_out, a1, hz), p(r_in, a1, hz)],
                      [(0, 0, 1)] * 4, [(0, 0), (1, 0), (1, 1), (0, 1)], [0, 1, 2, 0, 2, 3])
        back = _mesh([p(r_out, a0, -hz), p(r_in, a0, -hz), p(r_in, a1, -hz), p(r_out, a1, -hz)],
                     [(0, 0, -1)] * 4, [(0, 0), (1, 0), (1, 1), (0, 1)], [0, 1, 2, 0, 2, 3])
        parts += [front, back]
    return merge(*parts)



def grid_plane(width=1.0, depth=1.0, nx=1, nz=1, y=0.0, tile=1.0):
    """Horizontal rectangle centred on the Y axis at height y, normal +Y, split into nx × nz
    quads; its uvs are world coordinates / tile (so floor(u) + floor(v) gives a checker)."""
    pos, nor, uv, idx = [], [], [], []
    for j in range(nz + 1):
        z = depth / 2 - depth * j / nz
        for i in range(nx + 1):
            x = -width / 2 + width * i / nx
            pos.append((x, y, z))
            nor.append((0.0, 1.0, 0.0))
            uv.append((x / tile, -z / tile))
    w = nx + 1
    for j in range(nz):
        for i in range(nx):
            a, b, c, d = j * w + i, j * w + i + 1, (j + 1) * w + i + 1, (j + 1) * w + i
            idx += [a, b, c, a, c, d]
    return _mesh(pos, nor, uv, idx)


def _quat_rotate(q, v):
    x, y, z, w = q
    u = (x, y, z)
    t = _cross(u, v)
    t = (2 * t[0], 2 * t[1], 2 * t[2])
    c = _cross(u, t)
    return (v[0] + w * t[0] + c[0], v[1] + w * t[1] + c[1], v[2] + w * t[2] + c[2])


def transform(geometry, translation=(0, 0, 0), rotation=None, scale=None):
    """Copy of `geometry` with scale, then rotation (quaternion [x, y, z, w]), then
    translation baked into its vertices. Use it to build one rigid body out of parts that
    share a single node (and so a single pivot; see physics.md 2)."""
    sx, sy, sz = scale or (1, 1, 1)
    pos, nor = [], []
    for p in geometry["positions"]:
        v = (p[0] * sx, p[1] * sy, p[2] * sz)
        if rotation is not None:
            v = _quat_rotate(rotation, v)
        pos.append((v[0] + translation[0], v[1] + translation[1], v[2] + translation[2]))
    for n in geometry["normals"]:
        v = (n[0] / sx, n[1] / sy, n[2] / sz)
        if rotation is not None:
            v = _quat_rotate(rotation, v)
        nor.append(_norm(v))
    idx = list(geometry["indices"])
    if sx * sy * sz < 0:  # a mirroring scale flips the winding
        for i in range(0, len(idx), 3):
            idx[i + 1], idx[i + 2] = idx[i + 2], idx[i + 1]
    return _mesh(pos, nor, list(geometry["uvs"]), idx)


def partition(geometry, key, count):
    """Splits a mesh into `count` meshes by key(u, v) of each triangle's uv centroid (an
    integer in [0, count)): checkers and bands as separate materials, no texture needed."""
    parts = [[] for _ in range(count)]
    uv, idx = geometry["uvs"], geometry["indices"]
    for t in range(0, len(idx), 3):
        a, b, c = idx[t:t + 3]
        u = (uv[a][0] + uv[b][0] + uv[c][0]) / 3
        v = (uv[a][1] + uv[b][1] + uv[c][1]) / 3
        parts[key(u, v)].append((a, b, c))
    out = []
    for tris in parts:
        remap, m = {}, _mesh([], [], [], [])
        for tri in tris:
            for i in tri:
                if i not in remap:
                    remap[i] = len(m["positions"])
                    m["positions"].append(geometry["positions"][i])
                    m["normals"].append(geometry["normals"][i])
                    m["uvs"].append(uv[i])
                m["indices"].append(remap[i])
        out.append(m)
    return out


def triangle_count(*meshes):
    return sum(len(m["indices"]) // 3 for m in meshes)


# ---------------------------------------------------------------------------------------

class GltfBuilder:
    def __init__(self, generator="terrell gltf_builder.py"):
        self.gltf = {"asset": {"version": "2.0", "generator": generator},
                     "scene": 0, "scenes": [], "nodes": [], "meshes": [], "materials": [],
                     "accessors": [], "bufferViews": [], "buffers": [], "cameras": []}
        self.data = bytearray()
        self.lights = []
        self.extensions_used = set()
        self._children = set()

    # -- buffers -------------------------------------------------------------------------
    def _view(self, blob, target=None):
        while len(self.data) % 4:
            self.data.append(0)
        view = {"buffer": 0, "byteOffset": len(self.data), "byteLength": len(blob)}
        if target:
            view["target"] = target
        self.data += blob
        self.gltf["bufferViews"].append(view)
        return len(self.gltf["bufferViews"]) - 1

    def add_accessor(self, values, type_, component=FLOAT, minmax=False, target=ARRAY_BUFFER):
        """values: list of tuples (VEC*) or numbers (SCALAR)."""
        ncomp = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[type_]
        flat = [float(c) for v in values for c in v] if ncomp > 1 else list(values)
        fmt = {FLOAT: "f", UNSIGNED_SHORT: "H", UNSIGNED_INT: "I"}[component]
        blob = struct.pack("<%d%s" % (len(flat), fmt), *flat)
        acc = {"bufferView": self._view(blob, target), "componentType": component,
               "count": len(values), "type": type_}
        if minmax:
            acc["min"] = [min(v[i] for v in values) for i in range(ncomp)]
            acc["max"] = [max(v[i] for v in values) for i in range(ncomp)]
        self.gltf["accessors"].append(acc)
        return len(self.gltf["accessors"]) - 1

    # -- meshes / materials --------------------------------------------------------------
    def add_primitive(self, geometry, material=None):
        """Returns a primitive dict for add_mesh(primitives=[...])."""
        attrs = {"POSITION": self.add_accessor(geometry["positions"], "VEC3", minmax=True)}
        if geometry.get("normals"):
            attrs["NORMAL"] = self.add_accessor(geometry["normals"], "VEC3")
        if geometry.get("uvs"):
            attrs["TEXCOORD_0"] = self.add_accessor(geometry["uvs"], "VEC2")
        prim = {"attributes": attrs, "mode": 4}
        if geometry.get("indices") is not None:
            comp = UNSIGNED_SHORT if len(geometry["positions"]) < 65536 else UNSIGNED_INT
            prim["indices"] = self.add_accessor(geometry["indices"], "SCALAR", comp,
                                                target=ELEMENT_ARRAY_BUFFER)
        if material is not None:
            prim["material"] = material
        return prim

    def add_mesh(self, name, geometry=None, material=None, primitives=None, extras=None):
        prims = list(primitives or [])
        if geometry is not None:
            prims.insert(0, self.add_primitive(geometry, material))
        mesh = {"name": name, "primitives": prims}
        if extras:
            mesh["extras"] = extras
        self.gltf["meshes"].append(mesh)
        return len(self.gltf["meshes"]) - 1

    def add_material(self, name, base_color=(1, 1, 1, 1), metallic=0.0, roughness=1.0,
                     emissive=None, emissive_strength=None, ior=None, transmission=None,
                     double_sided=False, terrell=None, extras=None):
        """glTF metallic-roughness material; `terrell` is the extras.terrell dict."""
        bc = list(base_color) + [1.0] * (4 - len(base_color))
        mat = {"name": name, "pbrMetallicRoughness": {
            "baseColorFactor": bc, "metallicFactor": metallic, "roughnessFactor": roughness}}
        if emissive is not None:
            mat["emissiveFactor"] = list(emissive)
        ext = {}
        if emissive_strength is not None:
            ext["KHR_materials_emissive_strength"] = {"emissiveStrength": emissive_strength}
        if ior is not None:
            ext["KHR_materials_ior"] = {"ior": ior}
        if transmission is not None:
            ext["KHR_materials_transmission"] = {"transmissionFactor": transmission}
        if ext:
            mat["extensions"] = ext
            self.extensions_used.update(ext)
        if double_sided:
            mat["doubleSided"] = True
        ex = dict(extras or {})
        if terrell is not None:
            ex["terrell"] = terrell
        if ex:
            mat["extras"] = ex
        self.gltf["materials"].append(mat)
        return len(self.gltf["materials"]) - 1

    # -- cameras / lights ----------------------------------------------------------------
    def add_camera(self, name, yfov=0.8, aspect=None, znear=0.01, zfar=None, ortho=None):
        """Perspective by default; ortho=(xmag, ymag) for an orthographic camera."""
        if ortho is not None:
            cam = {"name": name, "type": "orthographic",
                   "orthographic": {"xmag": ortho[0], "ymag": ortho[1], "znear": znear,
                                    "zfar": zfar or 100.0}}
        else:
            p = {"yfov": yfov, "znear": znear}
            if aspect:
                p["aspectRatio"] = aspect
            if zfar:
                p["zfar"] = zfar
            cam = {"name": name, "type": "perspective", "perspective": p}
        self.gltf["cameras"].append(cam)
        return len(self.gltf["cameras"]) - 1

    def add_light(self, name, type_="point", color=(1, 1, 1), intensity=1.0, range_=None,
                  inner=None, outer=None, spectrum=None):
        """KHR_lights_punctual light; `spectrum` goes to extras.terrell.spectrum."""
        light = {"name": name, "type": type_, "color": list(color), "intensity": intensity}
        if range_ is not None:
            light["range"] = range_
        if type_ == "spot":
            light["spot"] = {}
            if inner is not None:
                light["spot"]["innerConeAngle"] = inner
            if outer is not None:
                light["spot"]["outerConeAngle"] = outer
        if spectrum is not None:
            light["extras"] = {"terrell": {"spectrum": spectrum}}
        self.lights.append(light)
        self.extensions_used.add("KHR_lights_punctual")
        return len(self.lights) - 1

    # -- nodes / scene -------------------------------------------------------------------
    def add_node(self, name=None, mesh=None, camera=None, light=None, translation=None,
                 rotation=None, scale=None, matrix=None, children=None, velocity=None,
                 extras=None):
        node = {}
        if name is not None:
            node["name"] = name
        for key, val in (("mesh", mesh), ("camera", camera)):
            if val is not None:
                node[key] = val
        if matrix is not None:
            node["matrix"] = list(matrix)
        for key, val in (("translation", translation), ("rotation", rotation), ("scale", scale)):
            if val is not None:
                node[key] = list(val)
        if children:
            node["children"] = list(children)
            self._children.update(children)
        if light is not None:
            node["extensions"] = {"KHR_lights_punctual": {"light": light}}
        ex = dict(extras or {})
        if velocity is not None:
            ex["velocity"] = list(velocity)
        if ex:
            node["extras"] = ex
        self.gltf["nodes"].append(node)
        return len(self.gltf["nodes"]) - 1

    def add_child(self, parent, child):
        self.gltf["nodes"][parent].setdefault("children", []).append(child)
        self._children.add(child)

    def set_scene(self, nodes=None, name="Scene", camera=None, environment=None, extras=None,
                  stars=None):
        """nodes defaults to every root node; camera/environment/stars go to extras.terrell."""
        if nodes is None:
            nodes = [i for i in range(len(self.gltf["nodes"])) if i not in self._children]
        scene = {"name": name, "nodes": list(nodes)}
        ex = dict(extras or {})
        t = {}
        if camera is not None:
            t["camera"] = camera
        if environment is not None:
            t["environment"] = environment
        if stars is not None:
            t["stars"] = stars
        if t:
            ex["terrell"] = t
        if ex:
            scene["extras"] = ex
        self.gltf["scenes"] = [scene]

    # -- output --------------------------------------------------------------------------
    def to_dict(self, embed=True):
        g = json.loads(json.dumps(self.gltf))
        if not g["scenes"]:
            self.set_scene()
            g["scenes"] = json.loads(json.dumps(self.gltf["scenes"]))
        for key in ("cameras", "materials", "meshes", "accessors", "bufferViews"):
            if not g[key]:
                del g[key]
        if self.data:
            buf = {"byteLength": len(self.data)}
            if embed:
                buf["uri"] = ("data:application/octet-stream;base64," +
                              base64.b64encode(bytes(self.data)).decode("ascii"))
            g["buffers"] = [buf]
        else:
            del g["buffers"]
        if self.lights:
            g.setdefault("extensions", {})["KHR_lights_punctual"] = {"lights": self.lights}
        if self.extensions_used:
            g["extensionsUsed"] = sorted(self.extensions_used)
        return g

    def write(self, path, indent=None):
        with open(path, "w") as f:
            json.dump(self.to_dict(), f, indent=indent, separators=(",", ":") if indent is None else None)
            f.write("\n")

    def to_glb(self):
        g = self.to_dict(embed=False)
        js = json.dumps(g, separators=(",", ":")).encode("utf-8")
        js += b" " * ((4 - len(js) % 4) % 4)
        bin_ = bytes(self.data) + b"\0" * ((4 - len(self.data) % 4) % 4)
        chunks = struct.pack("<II", len(js), 0x4E4F534A) + js
        if bin_:
            chunks += struct.pack("<II", len(bin_), 0x004E4942) + bin_
        return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks

    def write_glb(self, path):
        with open(path, "wb") as f:
            f.write(self.to_glb())
