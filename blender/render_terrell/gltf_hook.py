# Hooks into Blender's glTF exporter (io_scene_gltf2): they write terrell's extras
# (docs/scene-format.md, section 3) into any glTF export made while the add-on is enabled, so a
# file exported by hand renders the same from the command line.
import math
import struct

# The names of the add-on's property groups. The exporter's "Custom Properties" option copies
# every ID property into extras, these included; terrell would warn about them as unknown keys.
OWN_KEYS = ("terrell_motion", "terrell_settings")

# Blender's exporter turns a watt of light into 683 lumens; the same factor makes the World's
# radiance and emission strengths (W·m⁻²·sr⁻¹) luminances in cd/m². terrell's RGB sky of scale
# 1 has the luminance 683 ∫ȳ dλ cd/m², the EXR's terrell:luminancePerY.
WATTS_TO_LUMENS = 683.0
LUMINANCE_PER_Y = 72983.27

# Problems an export cannot express, for the render operator to report (the exporter has no way
# to pass them on). Cleared by whoever wants to read them.
notes = []


def to_gltf_axes(v, y_up=True):
    """Blender's (x, y, z) as glTF's Y-up axes: (x, z, -y), the exporter's own swizzle."""
    if not y_up:
        return [v[0], v[1], v[2]]
    return [v[0], v[2], -v[1]]


def shortest_float32(x):
    # Blender keeps the velocity in 32 bits: 0.6 comes back as 0.6000000238. Write the shortest
    # decimal with the same float32, i.e. what the user typed.
    f = struct.unpack('f', struct.pack('f', x))[0]
    for digits in range(1, 10):
        d = float(f"{f:.{digits}g}")
        if struct.unpack('f', struct.pack('f', d))[0] == f:
            return d + 0.0  # no -0.0 in the file
    return f + 0.0


def velocity_extras(blender_object, y_up=True):
    """The node extras terrell reads for this object, or {} for an object at rest."""
    motion = getattr(blender_object, "terrell_motion", None)
    if motion is None or not any(motion.velocity):
        return {}
    return {"velocity": [shortest_float32(c) for c in to_gltf_axes(motion.velocity, y_up)],
            "anchor": motion.anchor}


def fix_spot(light):
    """Blender's spots in the range glTF allows, which terrell holds to."""
    spot = light.get("spot") if isinstance(light, dict) else None
    if not spot:
        return
    # A spot of 180° has outerConeAngle π/2 rounded up in float32, just past glTF's limit.
    outer = min(spot.get("outerConeAngle", math.pi / 4), math.pi / 2)
    spot["outerConeAngle"] = outer
    # Blend 0 (a hard edge) is written as innerConeAngle = outerConeAngle, which glTF forbids:
    # a falloff over a ten-thousandth of the angle is as hard.
    if spot.get("innerConeAngle", 0.0) >= outer:
        spot["innerConeAngle"] = outer * (1.0 - 1e-4)


def _without_own_keys(extras):
    if not isinstance(extras, dict):
        return {}
    return {k: v for k, v in extras.items() if k not in OWN_KEYS}


def world_environment(world):
    """terrell's `environment` for a World's uniform background, or None for a black one."""
    if world is None:
        return None
    color, strength = list(world.color), 1.0
    if world.use_nodes and world.node_tree:
        output = next((n for n in world.node_tree.nodes
                       if n.type == 'OUTPUT_WORLD' and n.is_active_output), None)
        links = output.inputs["Surface"].links if output else ()
        if not links:
            return None
        background = links[0].from_node
        if background.type != 'BACKGROUND':
            notes.append(f"World '{world.name}': only a Background shader is rendered as the sky; "
                         f"its {background.name} node is not")
            return None
        if background.inputs["Color"].is_linked or background.inputs["Strength"].is_linked:
            notes.append(f"World '{world.name}': a textured background is not rendered; the sky "
                         "has the Background node's own colour and strength")
        color = list(background.inputs["Color"].default_value)[:3]
        strength = background.inputs["Strength"].default_value
    if strength <= 0 or not any(c > 0 for c in color):
        return None
    return {"rgb": [max(c, 0.0) for c in color],
            "scale": strength * WATTS_TO_LUMENS / LUMINANCE_PER_Y}


def _find_camera(nodes, name):
    for node in nodes or ():
        if node.name == name and node.camera is not None:
            return True
        if _find_camera(node.children, name):
            return True
    return False


class glTF2ExportUserExtension:
    def __init__(self):
        # One instance per export, which hands some materials to the material hook more than
        # once (a cached material is returned again for another UV map): convert each once.
        self._emission_converted = set()

    def gather_node_hook(self, gltf2_node, blender_object, export_settings):
        extras = _without_own_keys(gltf2_node.extras)
        if blender_object is not None:
            extras.update(velocity_extras(blender_object, export_settings.get('gltf_yup', True)))
        gltf2_node.extras = extras or None
        light = (gltf2_node.extensions or {}).get("KHR_lights_punctual")
        if light is not None and "light" in light.extension:
            fix_spot(light.extension["light"].extension)

    def gather_scene_hook(self, gltf2_scene, blender_scene, export_settings):
        extras = _without_own_keys(gltf2_scene.extras)
        # A scene custom property "terrell" (a dict) is the user's own: its keys win.
        terrell = dict(extras.get("terrell") or {})
        camera = blender_scene.camera
        if "camera" not in terrell and camera is not None and _find_camera(gltf2_scene.nodes, camera.name):
            terrell["camera"] = camera.name
        settings = getattr(blender_scene, "terrell_settings", None)
        if "environment" not in terrell and settings is not None and settings.world_sky:
            sky = world_environment(blender_scene.world)
            if sky:
                terrell["environment"] = sky
        if "timeScale" not in terrell and settings is not None and settings.keyframed_motion:
            terrell["timeScale"] = settings.time_scale
        if terrell:
            extras["terrell"] = terrell
        gltf2_scene.extras = extras or None

    def gather_material_hook(self, gltf2_material, blender_material, export_settings):
        # The exporter converts light units (W to cd or lux) but writes emission strengths as
        # Blender's W·m⁻²·sr⁻¹ numbers; terrell reads them as cd/m², as glTF defines. Without
        # this an emissive mesh would be 683 times too dim next to the lamps.
        if export_settings.get('gltf_lighting_mode', 'SPEC') != 'SPEC':
            return
        if not gltf2_material.emissive_factor or not any(gltf2_material.emissive_factor):
            return
        if id(gltf2_material) in self._emission_converted:
            return
        self._emission_converted.add(id(gltf2_material))
        from io_scene_gltf2.io.com.gltf2_io_extensions import Extension
        name = "KHR_materials_emissive_strength"
        extensions = gltf2_material.extensions or {}
        old = extensions.get(name)
        strength = old.extension["emissiveStrength"] if old is not None else 1.0
        extensions[name] = Extension(name, {"emissiveStrength": strength * WATTS_TO_LUMENS}, False)
        gltf2_material.extensions = extensions
