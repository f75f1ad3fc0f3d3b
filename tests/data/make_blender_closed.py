# Writes tests/data/blender_closed.glb with Debian's Blender (3.4), headless:
#   blender -b --factory-startup --python tests/data/make_blender_closed.py -- tests/data/blender_closed.glb
# Three closed meshes as Blender's own glTF exporter writes them, for the watertightness test
# (tests/test_watertight.cpp): an icosphere, a torus (not convex) and a bevelled cube. The
# exporter splits vertices at UV seams and sharp edges, so shared edges are made of distinct
# vertices with equal positions, which our own test meshes never have.
import sys

import bpy

out = sys.argv[sys.argv.index("--") + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=5, radius=1.0, location=(-3.0, 0.0, 0.0))
bpy.context.object.name = "icosphere"
bpy.ops.mesh.primitive_torus_add(major_radius=1.0, minor_radius=0.35, major_segments=96,
                                 minor_segments=48, location=(0.0, 0.0, 0.0))
bpy.context.object.name = "torus"
bpy.ops.object.shade_smooth()
bpy.ops.mesh.primitive_cube_add(size=1.6, location=(3.0, 0.0, 0.0))
cube = bpy.context.object
cube.name = "bevelled_cube"
bevel = cube.modifiers.new("bevel", "BEVEL")
bevel.width = 0.15
bevel.segments = 4
bpy.ops.object.modifier_apply(modifier="bevel")
bpy.ops.export_scene.gltf(filepath=out, export_format="GLB", export_apply=True,
                          export_texcoords=True, export_normals=True, export_materials="NONE")
