import bpy

from . import properties
from .render import TERRELL_OT_render

# Object types the exporter writes as meshes, empties, which can carry moving children, and
# cameras, which fly through the scene (the sky, the sun and the lamps stay at rest in it).
MOVABLE = {'MESH', 'CURVE', 'SURFACE', 'META', 'FONT', 'EMPTY', 'CAMERA'}


class OBJECT_PT_terrell_motion(bpy.types.Panel):
    bl_label = "Relativistic motion"
    bl_space_type = 'PROPERTIES'
    bl_region_type = 'WINDOW'
    bl_context = "object"

    @classmethod
    def poll(cls, context):
        return context.object is not None

    def draw(self, context):
        layout = self.layout
        obj = context.object
        if obj.type not in MOVABLE:
            # terrell's punctual lights are at rest in the scene; a moving lamp is an emissive mesh.
            layout.label(text=f"A {obj.type.lower()} is at rest in terrell's scene frame",
                         icon='INFO')
            return
        motion = obj.terrell_motion
        layout.use_property_split = True
        layout.prop(motion, "velocity", text="Velocity (c)")
        b = properties.speed(motion.velocity)
        row = layout.row()
        if b >= 1.0:
            row.alert = True
            row.label(text=f"|β| = {b:.4g}: must be below 1", icon='ERROR')
        elif b > 0.0:
            row.label(text=f"|β| = {b:.4g}, γ = {properties.lorentz_gamma(motion.velocity):.4g}")
        else:
            row.label(text="At rest" + (" (or moving with its parent)" if obj.parent else ""))
        sub = layout.column()
        sub.active = b > 0.0
        sub.prop(motion, "anchor")
        if obj.type == 'CAMERA':
            # A camera's own location is where it is, not where it is seen: "Where Seen" means
            # at the camera time, "At t = 0" at world time 0.
            sub.label(text="Where Seen: at its location at the camera time" if motion.anchor ==
                      'apparent' else "At t = 0: at its location at world time 0", icon='INFO')


class SCENE_PT_terrell(bpy.types.Panel):
    bl_label = "terrell"
    bl_space_type = 'PROPERTIES'
    bl_region_type = 'WINDOW'
    bl_context = "scene"

    def draw(self, context):
        layout = self.layout
        settings = context.scene.terrell_settings
        layout.operator(TERRELL_OT_render.bl_idname, icon='RENDER_STILL')
        path, why = properties.find_binary(context)
        if not path:
            layout.label(text=why, icon='ERROR')

        layout.use_property_split = True
        layout.use_property_decorate = False
        col = layout.column()
        col.prop(settings, "keyframed_motion")
        if settings.keyframed_motion:
            col.prop(settings, "time_scale")
            col.label(text=f"Camera time {properties.keyframed_camera_time(context.scene):.4g} m "
                           "(the current frame)")
        else:
            col.prop(settings, "camera_time")
        col.prop(settings, "model")
        col = layout.column(align=True)
        col.prop(settings, "spp")
        col.prop(settings, "wavelengths")
        col.prop(settings, "max_depth")
        r = context.scene.render
        col = layout.column()
        col.label(text=f"{r.resolution_x * r.resolution_percentage // 100} × "
                       f"{r.resolution_y * r.resolution_percentage // 100} px (Output Properties)")
        col.prop(settings, "view")
        col.prop(settings, "auto_exposure")
        sub = col.column()
        sub.active = not settings.auto_exposure
        sub.prop(settings, "exposure")
        col.prop(settings, "world_sky")
        col = layout.column(heading="Passes")
        col.prop(settings, "aovs")
        layout.prop(settings, "show")
        layout.prop(settings, "output")
