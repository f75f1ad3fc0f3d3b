import math
import os
import shutil

import bpy
from bpy.props import (BoolProperty, EnumProperty, FloatProperty, FloatVectorProperty,
                       IntProperty, StringProperty)

ADDON = __package__

# terrell's own OCIO views (its data/ocio/config.ocio), not Blender's view transforms: they only
# shape terrell's 8-bit preview, the EXR is never scaled.
VIEWS = {
    'STANDARD': "Standard",
    'ACES': "ACES 1.0 - SDR Video",
    'RAW': "Raw",
}


# terrell's --aov names, in its order.
AOVS = (
    ('alpha', "Alpha", "Share of samples that hit a surface (A)"),
    ('depth', "Depth", "Look-back distance of the first hit (Z)"),
    ('normal', "Normal", "Rest-frame shading normal of the first hit"),
    ('object', "Object", "glTF node index of the first hit (object.id)"),
    ('doppler', "Doppler", "Doppler factor of the first hit (doppler.D)"),
    ('time', "Time", "World time at which the first hit emitted its light (time.T)"),
)


def keyframed_camera_time(scene):
    """World time of the current frame when keyframes are world lines: the glTF exporter's
    animation time (frame / fps, from frame 0) times the scene's time scale."""
    fps = scene.render.fps / scene.render.fps_base
    return scene.terrell_settings.time_scale * scene.frame_current / fps


def speed(velocity):
    return math.sqrt(sum(c * c for c in velocity))


def lorentz_gamma(velocity):
    b = speed(velocity)
    return 1.0 / math.sqrt(1.0 - b * b) if b < 1.0 else math.inf


# Each component is held to [-1, 1] by the property itself; the length, which no property limit
# can hold, is checked where it matters: the panel shows it in red and the render operator
# refuses to run (an ERROR report naming the object). Rescaling the vector in an update callback
# instead would silently change a component the user did not touch.
class TerrellMotion(bpy.types.PropertyGroup):
    velocity: FloatVectorProperty(
        name="Velocity",
        description="Velocity as a fraction of the speed of light, in Blender's world axes; "
                    "its length |β| must be below 1. Children move with this object. On a "
                    "camera: the camera flies through the scene, whose sky and lamps stay at rest",
        size=3, subtype='XYZ', min=-1.0, max=1.0, soft_min=-0.99, soft_max=0.99,
        step=1, precision=4)
    anchor: EnumProperty(
        name="Anchor",
        description="What the object's location means for a moving object",
        items=(
            ('apparent', "Where Seen",
             "The camera sees the object's origin at its location, at the camera time (a "
             "camera: it is at its location at the camera time)"),
            ('t0', "At t = 0", "The object's origin is at its location at world time 0 and moves "
                               "on from there (light from it takes time to reach the camera)"),
        ),
        default='apparent')


class TerrellSettings(bpy.types.PropertyGroup):
    keyframed_motion: BoolProperty(
        name="Keyframed Motion",
        description="Export location keyframes as world lines (docs/physics.md 13): bodies and the "
                    "camera accelerate as animated, and the camera time is the current frame's",
        default=False)
    time_scale: FloatProperty(
        name="Light per Second",
        description="Metres of light-travel time per animation second (extras.terrell.timeScale): "
                    "at 1.25, an object animated at 1 m/s moves at 0.8 c",
        default=1.25, min=1e-6, soft_max=1e9, precision=4)
    camera_time: FloatProperty(
        name="Camera Time",
        description="Time at which the camera takes the picture, in scene units of length "
                    "(c = 1: 1 m is 3.336 ns of light travel)",
        default=0.0, precision=3)
    model: EnumProperty(
        name="Model",
        items=(
            ('lorentz', "Lorentz", "Exact special relativity"),
            ('sfarti2009', "Sfarti 2009", "The prescription of A. Sfarti's 2009 paper, as stated"),
        ),
        default='lorentz')
    spp: IntProperty(name="Samples", description="Samples per pixel", default=64, min=1,
                     soft_max=4096)
    wavelengths: IntProperty(name="Wavelengths", description="Wavelengths traced per path",
                             default=4, min=1, max=16)
    max_depth: IntProperty(name="Max Bounces",
                           description="Bounces per path; 1 is direct light only",
                           default=8, min=1, soft_max=64)
    view: EnumProperty(
        name="View",
        description="terrell's view transform for its preview image",
        items=[(key, name, "") for key, name in VIEWS.items()],
        default='STANDARD')
    auto_exposure: BoolProperty(
        name="Auto Exposure",
        description="Expose the preview so that its log-average luminance is middle grey",
        default=True)
    exposure: FloatProperty(name="Exposure", description="Preview exposure in stops",
                            default=0.0, soft_min=-10.0, soft_max=20.0, step=10, precision=2)
    aovs: EnumProperty(
        name="Passes",
        description="Extra channels in the EXR. Blender then reads it as a multilayer image "
                    "(the Image Editor's pass menu) and drops object.id, which it cannot name",
        items=AOVS,
        options={'ENUM_FLAG'}, default=set())
    world_sky: BoolProperty(
        name="Sky from World",
        description="Render the World's uniform background colour as terrell's sky",
        default=True)
    show: EnumProperty(
        name="Show",
        description="Which image the Image Editor shows after a render (both are loaded)",
        items=(
            ('PREVIEW', "Preview", "terrell's 8-bit preview, with the view and exposure above"),
            ('EXR', "EXR", "The absolute, linear EXR, through Blender's Color Management"),
        ),
        default='PREVIEW')
    output: StringProperty(
        name="Output",
        description="Where to write the EXR; empty: Blender's temporary folder",
        subtype='FILE_PATH', default="")


def repository_build():
    # A checkout whose blender/ folder is linked into Blender's add-ons renders with its own build.
    here = os.path.dirname(os.path.realpath(__file__))
    return os.path.join(os.path.dirname(os.path.dirname(here)), "build", "terrell")


def find_binary(context):
    """The terrell executable to run, or (None, why not)."""
    prefs = context.preferences.addons[ADDON].preferences
    if prefs.binary:
        path = bpy.path.abspath(prefs.binary)
        if os.path.isfile(path) and os.access(path, os.X_OK):
            return path, ""
        return None, f"terrell binary '{path}' (add-on preferences) is not an executable file"
    build = repository_build()
    if os.path.isfile(build) and os.access(build, os.X_OK):
        return build, ""
    found = shutil.which("terrell")
    if found:
        return found, ""
    return None, ("terrell binary not found: set its path in the add-on's preferences "
                  f"or put terrell on PATH (looked for {build} and on PATH)")


class TerrellPreferences(bpy.types.AddonPreferences):
    bl_idname = ADDON

    binary: StringProperty(
        name="terrell Binary",
        description="The terrell executable; empty: the build/terrell of the repository this "
                    "add-on lives in, else terrell on PATH",
        subtype='FILE_PATH', default="")

    def draw(self, context):
        self.layout.prop(self, "binary")
        path, why = find_binary(context)
        if path:
            self.layout.label(text=f"Using {path}", icon='CHECKMARK')
        else:
            self.layout.label(text=why, icon='ERROR')
