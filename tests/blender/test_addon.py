# The Blender add-on (blender/render_terrell) driven as a user's script would: run by
# tests/blender/run.sh as
#   blender -b --factory-startup --python-exit-code 1 --python test_addon.py -- TERRELL ADDON_DIR WORK
# with BLENDER_USER_SCRIPTS and BLENDER_USER_CONFIG in a temporary folder, so the add-on is
# installed from a zip, as a user would, without touching anyone's Blender set-up.
import json
import math
import os
import struct
import sys
import unittest
import zipfile

import bpy
from bpy_extras.object_utils import world_to_camera_view
from mathutils import Vector

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import exr  # noqa: E402

TERRELL, ADDON_DIR, WORK = sys.argv[sys.argv.index("--") + 1:][:3]
ADDON = os.path.basename(os.path.normpath(ADDON_DIR))
WIDTH, HEIGHT = 64, 36


def install_addon():
    archive = os.path.join(WORK, ADDON + ".zip")
    with zipfile.ZipFile(archive, "w") as z:
        for name in sorted(os.listdir(ADDON_DIR)):
            if name.endswith(".py"):
                z.write(os.path.join(ADDON_DIR, name), f"{ADDON}/{name}")
    bpy.ops.preferences.addon_install(filepath=archive, overwrite=True)
    bpy.ops.preferences.addon_enable(module=ADDON)
    bpy.context.preferences.addons[ADDON].preferences.binary = TERRELL


def glb_json(path):
    with open(path, "rb") as f:
        data = f.read()
    length, kind = struct.unpack_from("<I4s", data, 12)
    assert kind == b"JSON"
    return json.loads(data[20:20 + length])


def exported_scene():
    return glb_json(os.path.join(bpy.app.tempdir, "terrell", "scene.glb"))


def look_at(obj, target):
    direction = Vector(target) - obj.location
    obj.rotation_euler = direction.to_track_quat('-Z', 'Y').to_euler()


def lambert_material(name, rgb):
    # The material custom property "terrell" reaches the file as extras.terrell.
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    m.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (*rgb, 1.0)
    m["terrell"] = {"bsdf": "lambert"}
    return m


def add_mesh(op, name, material, **kwargs):
    op(**kwargs)
    obj = bpy.context.active_object
    obj.name = name
    obj.data.materials.append(material)
    return obj


def add_light(name, kind, energy, location, rotation=(0.0, 0.0, 0.0)):
    light = bpy.data.lights.new(name, kind)
    light.energy = energy
    obj = bpy.data.objects.new(name, light)
    obj.location, obj.rotation_euler = location, rotation
    bpy.context.scene.collection.objects.link(obj)
    return obj


def add_camera(location, target):
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    cam.location = location
    look_at(cam, target)
    bpy.context.scene.collection.objects.link(cam)
    bpy.context.scene.camera = cam
    return cam


def empty_scene():
    # Data too, so that every test's names are its own ("Lamp", not "Lamp.001").
    for collection in (bpy.data.objects, bpy.data.meshes, bpy.data.materials, bpy.data.lights,
                       bpy.data.cameras):
        for item in list(collection):
            collection.remove(item)
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y = WIDTH, HEIGHT
    scene.render.resolution_percentage = 100
    scene.terrell_settings.output = os.path.join(WORK, "render.exr")
    scene.terrell_settings.spp = 16
    if os.path.exists(scene.terrell_settings.output):
        os.remove(scene.terrell_settings.output)
    return scene


def cube_scene():
    """A red cube on a grey floor, a sun of 3 W/m², a 1000 W point light and a hard-edged 180°
    spot (which Blender writes outside glTF's range); camera on +X."""
    scene = empty_scene()
    add_mesh(bpy.ops.mesh.primitive_plane_add, "Floor", lambert_material("Floor", (0.5, 0.5, 0.5)),
             size=20.0)
    cube = add_mesh(bpy.ops.mesh.primitive_cube_add, "Cube", lambert_material("Red", (0.8, 0.1, 0.1)),
                    size=1.0, location=(0.0, 0.0, 0.5))
    add_light("Sun", 'SUN', 3.0, (0.0, 0.0, 5.0), (math.radians(30), math.radians(20), 0.0))
    add_light("Lamp", 'POINT', 1000.0, (2.0, 2.0, 3.0))
    spot = add_light("Spot", 'SPOT', 200.0, (-2.0, 1.0, 4.0))
    spot.data.spot_size, spot.data.spot_blend = math.pi, 0.0
    cam = add_camera((6.0, 0.0, 1.5), (0.0, 0.0, 0.5))
    return scene, cube, cam


def render():
    return bpy.ops.terrell.render()


def moving_groups(attributes):
    betas = [tuple(float(c) for c in attributes[f"terrell:group{g}:beta"].split(","))
             for g in range(attributes["terrell:velocityGroups"])]
    return [b for b in betas if any(b)]


class AddonTest(unittest.TestCase):
    def test_a_moving_body_is_rendered_with_its_velocity_in_gltf_axes(self):
        scene, cube, cam = cube_scene()
        settings = scene.terrell_settings
        settings.model = 'sfarti2009'
        settings.aovs = {'object'}
        settings.camera_time, settings.wavelengths = 0.1, 3
        settings.view, settings.auto_exposure, settings.exposure = 'ACES', False, 1.5
        scene.render.resolution_x, scene.render.resolution_y = 2 * WIDTH, 2 * HEIGHT
        scene.render.resolution_percentage = 50
        # Along Blender's +Y, across the view: glTF's -Z (and 0.6 as typed, not as its float32).
        cube.terrell_motion.velocity = (0.0, 0.6, 0.0)
        self.assertEqual(cube.terrell_motion.anchor, 'apparent')
        self.assertEqual(render(), {'FINISHED'})

        attributes, width, height, channels = exr.read(scene.terrell_settings.output)
        self.assertEqual((width, height), (WIDTH, HEIGHT))
        self.assertEqual(attributes["terrell:model"], "sfarti2009")
        self.assertEqual(attributes["terrell:camera"], "Camera")
        self.assertEqual(moving_groups(attributes), [(0.0, 0.0, -0.6)])
        self.assertEqual(attributes["terrell:spp"], 16)
        self.assertEqual(attributes["terrell:wavelengths"], 3)
        self.assertEqual(attributes["terrell:cameraTime"], 0.1)
        self.assertEqual(attributes["terrell:previewView"], "ACES 1.0 - SDR Video")
        self.assertEqual(attributes["terrell:previewExposure"], 1.5)

        # Only the node that moves carries extras; the add-on's own properties stay out.
        gltf = exported_scene()
        nodes = {n["name"]: (i, n) for i, n in enumerate(gltf["nodes"])}
        self.assertEqual(nodes["Cube"][1].get("extras"), {"velocity": [0.0, 0.0, -0.6],
                                                          "anchor": "apparent"})
        for name in ("Floor", "Sun", "Lamp", "Spot", "Camera"):
            self.assertNotIn("extras", nodes[name][1], name)
        self.assertEqual(gltf["scenes"][0]["extras"]["terrell"]["camera"], "Camera")

        # Anchored where seen: the cube's centre is seen where Blender projects it.
        u, v, _ = world_to_camera_view(scene, cam, cube.location)
        x, y = int(u * WIDTH), int((1.0 - v) * HEIGHT)
        ids = channels["object.id"]
        self.assertEqual(ids[y * WIDTH + x], nodes["Cube"][0])
        self.assertIn(nodes["Floor"][0], ids)

        # The images are in Blender (with an object.id channel, Blender 3.4 sees the EXR as a
        # multilayer file and gives Python no pixels: they are checked in the next test).
        self.assertEqual(bpy.path.abspath(bpy.data.images["terrell"].filepath),
                         scene.terrell_settings.output)
        self.assertEqual(tuple(bpy.data.images["terrell preview"].size), (WIDTH, HEIGHT))
        # The loader had nothing to say about Blender's file (the summary's Doppler notes are
        # physics, not the file).
        log = bpy.data.texts["terrell log"].as_string().splitlines()
        self.assertEqual([l for l in log if l.startswith("terrell: warning:")], [])
        self.assertEqual(log[-1], "exit status 0")

    def test_keyframed_motion_is_exported_as_a_world_line(self):
        # The cube keyed at frames 0 and 48 (2 s at 24 fps), 2 m along Blender's +Y, linearly:
        # 1 m/s of animation, 0.8 c at 1.25 m of light-travel time per animation second.
        scene, cube, cam = cube_scene()
        settings = scene.terrell_settings
        settings.keyframed_motion, settings.time_scale, settings.model = True, 1.25, 'lorentz'
        scene.render.fps, scene.render.fps_base = 24, 1.0
        scene.frame_start, scene.frame_end = 0, 48
        for frame, y in ((0, -1.0), (48, 1.0)):
            cube.location = (0.0, y, 0.5)
            cube.keyframe_insert("location", frame=frame)
        for fc in cube.animation_data.action.fcurves:
            for k in fc.keyframe_points:
                k.interpolation = 'LINEAR'
        scene.frame_set(24)
        self.assertEqual(render(), {'FINISHED'})
        gltf = exported_scene()
        self.assertEqual(gltf["scenes"][0]["extras"]["terrell"]["timeScale"], 1.25)
        paths = [c["target"]["path"] for a in gltf.get("animations", []) for c in a["channels"]]
        self.assertIn("translation", paths)
        attributes, _, _, _ = exr.read(scene.terrell_settings.output)
        self.assertAlmostEqual(attributes["terrell:cameraTime"], 1.25)
        speeds = [math.sqrt(sum(c * c for c in b)) for b in moving_groups(attributes)]
        self.assertTrue(any(abs(v - 0.8) < 1e-5 for v in speeds), speeds)
        log = bpy.data.texts["terrell log"].as_string().splitlines()
        self.assertEqual(log[-1], "exit status 0")

    def test_a_moving_camera_flies_through_the_scene_at_rest(self):
        # The camera's Relativistic motion panel: flying at 0.3 c along Blender's -X (glTF's -X)
        # towards the cube, with the lamps and the sky at rest in the scene. Seen from the moving
        # camera the scene ahead is blue-shifted and beamed (D up to 1.36; faster, the visible
        # band would come from beyond 830 nm, where Blender's RGB lamps have no light), and
        # aberration squeezes it towards the direction of motion — 9.5° above the view axis,
        # which looks down at the cube: the cube looks smaller and moves up towards where that
        # direction is seen.
        velocity = Vector((-0.3, 0.0, 0.0))

        def render_flying(beta):
            scene, cube, cam = cube_scene()
            scene.terrell_settings.aovs = {'object'}
            scene.terrell_settings.model = 'lorentz'
            cam.terrell_motion.velocity = beta
            self.assertEqual(render(), {'FINISHED'})
            attributes, width, height, channels = exr.read(scene.terrell_settings.output)
            nodes = {n["name"]: (i, n) for i, n in enumerate(exported_scene()["nodes"])}
            r, g, b = (sum(channels[c]) for c in "RGB")
            ids = channels["object.id"]
            cube_pixels = [(k % width + 0.5, k // width + 0.5) for k, i in enumerate(ids)
                           if i == nodes["Cube"][0]]
            centroid = Vector((sum(p[0] for p in cube_pixels), sum(p[1] for p in cube_pixels)))
            centroid /= max(1, len(cube_pixels))
            u, v, _ = world_to_camera_view(scene, cam, cam.location + velocity.normalized())
            ahead = Vector((u * width, (1.0 - v) * height))
            beta = tuple(float(c) for c in attributes["terrell:cameraVelocity"].split(","))
            # Y is linear in RGB, out-of-gamut (negative) channels included.
            luminance = 0.2126 * r + 0.7152 * g + 0.0722 * b
            return dict(node=nodes["Camera"][1], beta=beta, blue=b / (r + g + b), Y=luminance,
                        pixels=len(cube_pixels), off_axis=(centroid - ahead).length)

        rest = render_flying((0.0, 0.0, 0.0))
        self.assertNotIn("extras", rest["node"])
        self.assertEqual(rest["beta"], (0.0, 0.0, 0.0))
        flying = render_flying(velocity)
        self.assertEqual(flying["node"].get("extras"), {"velocity": [-0.3, 0.0, 0.0],
                                                        "anchor": "apparent"})
        self.assertEqual(flying["beta"], (-0.3, 0.0, 0.0))
        print("moving camera: " + ", ".join(f"{k} {rest[k]:.4g} -> {flying[k]:.4g}"
                                            for k in ("blue", "Y", "pixels", "off_axis")))
        self.assertGreater(flying["blue"], 1.2 * rest["blue"])
        self.assertGreater(flying["Y"], 2.0 * rest["Y"])  # beamed: brighter ahead
        # Near the direction of motion aberration scales angles from it by
        # tan(θ'/2) / tan(θ/2) = sqrt((1 - β) / (1 + β)) = 0.734, and areas by its square.
        squeeze = math.sqrt((1.0 - velocity.length) / (1.0 + velocity.length))
        self.assertAlmostEqual(flying["off_axis"] / rest["off_axis"], squeeze, delta=0.08)
        self.assertAlmostEqual(flying["pixels"] / rest["pixels"], squeeze ** 2, delta=0.12)
        log = bpy.data.texts["terrell log"].as_string().splitlines()
        self.assertEqual([l for l in log if l.startswith("terrell: warning:")], [])
        self.assertIn("  camera  moving at (-0.3, 0, 0) c, |beta| 0.3", log)
        # The paper's model cannot move the camera: terrell's one line is the error report.
        bpy.context.scene.terrell_settings.model = 'sfarti2009'
        with self.assertRaises(RuntimeError) as e:
            render()
        self.assertIn("--model sfarti2009: a moving camera (velocity -0.3,0,0)", str(e.exception))

    def test_a_floor_under_blenders_sun_point_light_and_world_has_their_luminance(self):
        # Blender's watts through the exporter's candela and lux and the add-on's sky to the
        # EXR: a white Lambertian floor seen from above, its luminance by hand at every pixel.
        scene = empty_scene()
        scene.terrell_settings.spp = 64
        scene.terrell_settings.aovs = set()
        rho = 0.8
        add_mesh(bpy.ops.mesh.primitive_plane_add, "Floor", lambert_material("White", (rho,) * 3),
                 size=40.0)
        sun = add_light("Sun", 'SUN', 3.0, (0.0, 0.0, 5.0), (math.radians(40), 0.0, 0.0))
        lamp = add_light("Lamp", 'POINT', 1000.0, (1.0, 0.5, 2.0))
        height = 4.0
        cam = add_camera((0.0, 0.0, height), (0.0, 0.0, 0.0))
        sky = scene.world.node_tree.nodes["Background"].inputs
        sky_luminance = 683.0 * sky["Strength"].default_value * sky["Color"].default_value[1]
        self.assertEqual(render(), {'FINISHED'})

        attributes, width, height_px, channels = exr.read(scene.terrell_settings.output)
        per_y = attributes["terrell:luminancePerY"]
        sun_dir = sun.matrix_world.to_3x3() @ Vector((0.0, 0.0, -1.0))
        sun_lux, lamp_cd = 683.0 * 3.0, 1000.0 * 683.0 / (4.0 * math.pi)
        half_width = math.tan(cam.data.angle_x / 2.0)
        measured, expected = 0.0, 0.0
        for j in range(height_px):
            for i in range(width):
                # The floor point under pixel (i, j) of a camera looking straight down.
                sx = ((i + 0.5) / width * 2.0 - 1.0) * half_width
                sy = (1.0 - (j + 0.5) / height_px * 2.0) * half_width * height_px / width
                p = Vector((sx * height, sy * height, 0.0))
                to_lamp = lamp.location - p
                irradiance = (sun_lux * max(0.0, -sun_dir.z)
                              + lamp_cd * to_lamp.z / to_lamp.length ** 3)
                expected += rho / math.pi * irradiance + rho * sky_luminance
                k = j * width + i
                measured += per_y * (0.2126 * channels["R"][k] + 0.7152 * channels["G"][k]
                                     + 0.0722 * channels["B"][k])
        print(f"floor luminance: measured / expected = {measured / expected:.4f}")
        self.assertAlmostEqual(measured / expected, 1.0, delta=0.03)
        # Blender's own reading of the EXR: the same pixels (its rows go bottom up).
        image = bpy.data.images["terrell"]
        self.assertEqual(tuple(image.size), (width, height_px))
        pixels = image.pixels[:]
        for i, j in ((0, 0), (width - 1, 0), (width // 2, height_px // 2), (3, height_px - 1)):
            self.assertAlmostEqual(pixels[4 * ((height_px - 1 - j) * width + i)],
                                   channels["R"][j * width + i], places=6)
        env = exported_scene()["scenes"][0]["extras"]["terrell"]["environment"]
        self.assertAlmostEqual(env["scale"] * per_y, 683.0 * sky["Strength"].default_value, delta=0.1)

    def test_a_white_principled_bsdf_in_a_white_furnace_has_no_grazing_glow(self):
        # Blender's default Principled BSDF (roughness 0.5, specular 0.5), made white, on a floor
        # seen up to 89° from its normal at its far edge and on a ball, under a white World and
        # no lights: in terrell's energy-conserving glTF form every pixel of them is the sky's,
        # within the noise (docs/physics.md 14). The form as specified, asked for by the
        # material's custom property, glows at the floor's far rows (1.1 to 1.15 there).
        scene = empty_scene()
        scene.terrell_settings.spp = 64
        scene.terrell_settings.aovs = {'object'}
        white = bpy.data.materials.new("White")
        white.use_nodes = True
        white.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (1, 1, 1, 1)
        add_mesh(bpy.ops.mesh.primitive_plane_add, "Floor", white, size=40.0)
        add_mesh(bpy.ops.mesh.primitive_uv_sphere_add, "Ball", white, radius=0.5,
                 location=(0.0, 3.0, 1.2))
        sky = scene.world.node_tree.nodes["Background"].inputs
        sky["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
        sky["Strength"].default_value = 1.0
        add_camera((0.0, -2.0, 0.4), (0.0, 6.0, 0.6))

        def ratios():
            """The sky-relative luminance of each floor row (far rows first) and of the ball."""
            self.assertEqual(render(), {'FINISHED'})
            _, width, height, channels = exr.read(scene.terrell_settings.output)
            nodes = [n["name"] for n in exported_scene()["nodes"]]
            floor, ball = nodes.index("Floor"), nodes.index("Ball")
            y = [0.2126 * r + 0.7152 * g + 0.0722 * b
                 for r, g, b in zip(channels["R"], channels["G"], channels["B"])]
            ids = channels["object.id"]
            sky_pixels = [y[k] for k in range(width * height) if ids[k] == -1]
            sky_y = sum(sky_pixels) / len(sky_pixels)
            rows = []
            for j in range(height):
                row = [y[j * width + i] for i in range(width) if ids[j * width + i] == floor]
                if len(row) == width:  # whole rows only: no pixel shares the sky's edge
                    rows.append(sum(row) / len(row) / sky_y)
            ball_y = [y[k] for k in range(width * height) if ids[k] == ball]
            return rows, sum(ball_y) / len(ball_y) / sky_y

        rows, ball = ratios()
        print("furnace, energy-conserving: floor rows far to near " +
              " ".join(f"{r:.3f}" for r in rows) + f", ball {ball:.3f}")
        self.assertGreater(len(rows), 8)
        for r in rows:
            self.assertAlmostEqual(r, 1.0, delta=0.02)
        self.assertAlmostEqual(ball, 1.0, delta=0.02)

        white["terrell"] = {"energy": "specified"}
        rows, _ = ratios()
        print("furnace, as specified: floor rows far to near " + " ".join(f"{r:.3f}" for r in rows))
        self.assertGreater(max(rows[:3]), 1.05)

    def test_an_emissive_mesh_has_blenders_emission_strength_at_683_cd_per_m2_per_unit(self):
        # Blender's exporter writes emission strength as it is; the add-on makes it cd/m² as it
        # makes the World's: a panel of strength 5 seen head-on, no lights, no sky.
        scene = empty_scene()
        scene.terrell_settings.world_sky = False
        glow = bpy.data.materials.new("Glow")
        glow.use_nodes = True
        bsdf = glow.node_tree.nodes["Principled BSDF"].inputs
        color, strength = (1.0, 0.5, 0.25), 5.0
        bsdf["Emission"].default_value = (*color, 1.0)
        bsdf["Emission Strength"].default_value = strength
        bsdf["Base Color"].default_value = (0.0, 0.0, 0.0, 1.0)
        add_mesh(bpy.ops.mesh.primitive_plane_add, "Panel", glow, size=20.0)
        add_camera((0.0, 0.0, 3.0), (0.0, 0.0, 0.0))
        self.assertEqual(render(), {'FINISHED'})

        self.assertNotIn("environment", exported_scene()["scenes"][0]["extras"]["terrell"])
        attributes, width, height, channels = exr.read(scene.terrell_settings.output)
        k = (height // 2) * width + width // 2
        luminance = attributes["terrell:luminancePerY"] * (
            0.2126 * channels["R"][k] + 0.7152 * channels["G"][k] + 0.0722 * channels["B"][k])
        expected = 683.0 * strength * (0.2126 * color[0] + 0.7152 * color[1] + 0.0722 * color[2])
        self.assertAlmostEqual(luminance / expected, 1.0, delta=0.02)

    def test_a_velocity_of_c_or_more_is_refused_with_an_error_report(self):
        scene, cube, _ = cube_scene()
        cube.terrell_motion.velocity = (0.8, 0.7, 0.0)  # |β| = 1.063
        with self.assertRaises(RuntimeError) as e:
            render()
        self.assertIn("Object 'Cube': velocity |β| = 1.06301 must be below 1", str(e.exception))
        self.assertFalse(os.path.exists(scene.terrell_settings.output))

    def test_a_terrell_error_becomes_an_error_report(self):
        # A punctual light carried by a moving body: the exporter writes it, terrell refuses it.
        scene, cube, _ = cube_scene()
        cube.terrell_motion.velocity = (0.3, 0.0, 0.0)
        bpy.data.objects["Lamp"].parent = cube
        with self.assertRaises(RuntimeError) as e:
            render()
        message = str(e.exception)
        self.assertIn("terrell: error: ", message)
        self.assertIn("(Lamp) under a node moving with [0.3,0,0]", message)
        self.assertFalse(os.path.exists(scene.terrell_settings.output))

    def test_a_missing_binary_is_an_error_report(self):
        cube_scene()
        prefs = bpy.context.preferences.addons[ADDON].preferences
        prefs.binary = os.path.join(WORK, "no-such-terrell")
        try:
            with self.assertRaises(RuntimeError) as e:
                render()
            self.assertIn("is not an executable file", str(e.exception))
        finally:
            prefs.binary = TERRELL


if __name__ == "__main__":
    install_addon()
    result = unittest.main(argv=[sys.argv[0], "-v"], exit=False).result
    run, bad = result.testsRun, len(result.failures) + len(result.errors)
    print(f"{run - bad} passed, {bad} failed")
    if bad or run == 0:
        sys.exit(1)
