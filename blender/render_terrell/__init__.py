# terrell for Blender: relativistic motion on objects, and a render operator that exports the
# scene to glTF and runs the terrell binary on it. README.md, section "Blender", explains its use;
# docs/scene-format.md the file it writes.

bl_info = {
    "name": "terrell",
    "author": "terrell",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "Properties > Object > Relativistic motion; Properties > Scene > terrell; Render menu",
    "description": "Render scenes moving at relativistic speeds with the terrell spectral path tracer",
    "category": "Render",
}

import bpy

from . import gltf_hook, panels, properties, render

# Blender's glTF exporter looks this name up in the module of every enabled add-on and calls its
# hooks while exporting: that is how velocities reach the file without touching the user's
# custom properties.
glTF2ExportUserExtension = gltf_hook.glTF2ExportUserExtension

_classes = (
    properties.TerrellMotion,
    properties.TerrellSettings,
    properties.TerrellPreferences,
    render.TERRELL_OT_render,
    panels.OBJECT_PT_terrell_motion,
    panels.SCENE_PT_terrell,
)


def _render_menu(self, context):
    self.layout.separator()
    self.layout.operator(render.TERRELL_OT_render.bl_idname, icon='RENDER_STILL')


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.Object.terrell_motion = bpy.props.PointerProperty(type=properties.TerrellMotion)
    bpy.types.Scene.terrell_settings = bpy.props.PointerProperty(type=properties.TerrellSettings)
    bpy.types.TOPBAR_MT_render.append(_render_menu)


def unregister():
    bpy.types.TOPBAR_MT_render.remove(_render_menu)
    del bpy.types.Scene.terrell_settings
    del bpy.types.Object.terrell_motion
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
