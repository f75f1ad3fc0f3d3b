import os
import queue
import re
import signal
import subprocess
import threading

import bpy

from . import gltf_hook, properties
from .gltf_hook import shortest_float32

# `--progress log` prints "terrell: render  37.5%, 1.2 s elapsed, ~2.0 s left" (stderr).
PROGRESS = re.compile(r"^terrell: (.+?)\s+(\d+(?:\.\d+)?)%, (.*)$")
LOG_TEXT = "terrell log"
EXR_IMAGE = "terrell"
PREVIEW_IMAGE = "terrell preview"
# Beyond this many, warnings are counted in one report and listed in the log text only.
MAX_WARNING_REPORTS = 8


def number(x):
    # Blender's float properties are 32-bit: pass 0.1 as typed, not as 0.10000000149.
    return repr(shortest_float32(x))


class TerrellJob:
    """One `terrell render` process; its output is read by two threads so it never blocks."""

    def __init__(self, argv, exr, preview):
        self.argv, self.exr, self.preview = argv, exr, preview
        self.log, self.warnings, self.errors = [], [], []
        self.fraction, self.status = 0.0, "terrell: starting"
        self._in_warning_block = False
        self._lines = queue.Queue()
        self._open = 2
        self.proc = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True, errors='replace',
                                     bufsize=1)
        for stream in (self.proc.stdout, self.proc.stderr):
            threading.Thread(target=self._pump, args=(stream,), daemon=True).start()

    def _pump(self, stream):
        for line in stream:
            self._lines.put(line.rstrip("\n"))
        self._lines.put(None)

    def _read(self, line):
        self.log.append(line)
        m = PROGRESS.match(line)
        if m:
            self.fraction = float(m.group(2)) / 100.0
            self.status = f"terrell: {m.group(1)} {m.group(2)} %, {m.group(3)}"
        elif line.startswith("terrell: warning: "):
            self.warnings.append(line[len("terrell: warning: "):])
        elif line.startswith("terrell: error: ") or line.startswith("terrell: internal error: "):
            self.errors.append(line)
        elif line == "warnings:":
            # The summary's closing block: render-time warnings, one per indented line.
            self._in_warning_block = True
        elif self._in_warning_block and line.startswith("  "):
            self.warnings.append(line.strip())

    def poll(self, timeout=0.0):
        """Takes in what terrell printed; True while it still runs."""
        try:
            line = self._lines.get(timeout=timeout) if timeout > 0 else self._lines.get_nowait()
            while True:
                if line is None:
                    self._open -= 1
                else:
                    self._read(line)
                line = self._lines.get_nowait()
        except queue.Empty:
            pass
        return self._open > 0 or self.proc.poll() is None

    def stop(self):
        # terrell finishes the tiles in flight, writes the partial image and exits with 130.
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)

    @property
    def returncode(self):
        return self.proc.wait()


def _scene_problems(scene):
    """Errors that stop the render before anything is exported, and warnings."""
    errors, warnings = [], []
    if scene.camera is None:
        errors.append("The scene has no active camera for terrell to render from")
    for obj in scene.objects:
        b = properties.speed(obj.terrell_motion.velocity)
        if b >= 1.0:
            errors.append(f"Object '{obj.name}': velocity |β| = {b:.6g} must be below 1 "
                          "(Object Properties > Relativistic motion)")
        if obj.type == 'LIGHT' and obj.data.type == 'AREA' and not obj.hide_render:
            warnings.append(f"Area light '{obj.name}' is not rendered: glTF has no area lights "
                            "(an emissive mesh is one)")
    return errors, warnings


def _load_image(name, path):
    img = bpy.data.images.get(name)
    if img is None:
        img = bpy.data.images.load(path, check_existing=False)
        img.name = name
    else:
        img.filepath = path
        img.reload()
    return img


def _show(context, image):
    wm = context.window_manager
    for window in wm.windows:
        for area in window.screen.areas:
            if area.type == 'IMAGE_EDITOR':
                area.spaces.active.image = image
                area.tag_redraw()
                return
    if context.window is None:
        return
    window = context.window

    # As Blender shows its own renders: Render > View Render opens an Image Editor (in a new
    # window by default). Only once the operator has returned: in Blender 3.4 a window opened
    # from inside the modal handler made that handler run a second time.
    def open_image_editor():
        with bpy.context.temp_override(window=window):
            bpy.ops.render.view_show('INVOKE_DEFAULT')
        for w in bpy.context.window_manager.windows:
            for area in w.screen.areas:
                if area.type == 'IMAGE_EDITOR':
                    area.spaces.active.image = image
                    # The editor was framed for the empty Render Result.
                    region = next(r for r in area.regions if r.type == 'WINDOW')
                    with bpy.context.temp_override(window=w, area=area, region=region):
                        bpy.ops.image.view_all(fit_view=True)
        return None

    bpy.app.timers.register(open_image_editor, first_interval=0.01)


class TERRELL_OT_render(bpy.types.Operator):
    bl_idname = "terrell.render"
    bl_label = "Render with terrell"
    bl_description = ("Export the scene to glTF with its velocities, render it with terrell and "
                      "show the image (Esc stops the render, keeping the samples so far)")
    bl_options = {'REGISTER'}

    # One render at a time: they would share the temporary files.
    _running = False

    @classmethod
    def poll(cls, context):
        if cls._running:
            cls.poll_message_set("A terrell render is running")
            return False
        return context.scene is not None

    def _start(self, context):
        scene = context.scene
        settings = scene.terrell_settings
        binary, why = properties.find_binary(context)
        errors, warnings = _scene_problems(scene)
        if not binary:
            errors.insert(0, why)
        if errors:
            for e in errors:
                self.report({'ERROR'}, e)
            return None
        for w in warnings:
            self.report({'WARNING'}, w)

        folder = os.path.join(bpy.app.tempdir, "terrell")
        os.makedirs(folder, exist_ok=True)
        scene_path = os.path.join(folder, "scene.glb")
        preview = os.path.join(folder, "preview.png")
        exr = os.path.join(folder, "render.exr")
        if settings.output:
            exr = bpy.path.abspath(settings.output)
            exr += "" if exr.lower().endswith(".exr") else ".exr"
        # A failed export or render must not leave the previous one's files to be shown again
        # (a file at the user's own output path is theirs until terrell replaces it).
        for stale in (scene_path, preview, os.path.join(folder, "render.exr")):
            if os.path.exists(stale):
                os.remove(stale)

        gltf_hook.notes.clear()
        try:
            bpy.ops.export_scene.gltf(
                filepath=scene_path, export_format='GLB', use_active_scene=True,
                use_renderable=True, export_extras=True, export_cameras=True, export_lights=True,
                export_apply=True, export_tangents=True, export_colors=False,
                # Location keyframes are world lines when asked for (docs/physics.md 13);
                # otherwise the scene at the current frame, in uniform motion.
                export_animations=settings.keyframed_motion, export_skins=False, export_morph=False,
                will_save_settings=False)
        except RuntimeError as e:
            self.report({'ERROR'}, f"glTF export failed: {e}")
            return None
        for note in gltf_hook.notes:
            self.report({'WARNING'}, note)

        r = scene.render
        width = max(1, r.resolution_x * r.resolution_percentage // 100)
        height = max(1, r.resolution_y * r.resolution_percentage // 100)
        argv = [binary, "render", scene_path, "-o", exr, "--preview", preview,
                "--progress", "log", "--camera", scene.camera.name,
                "--width", str(width), "--height", str(height),
                "--spp", str(settings.spp), "--wavelengths", str(settings.wavelengths),
                "--max-depth", str(settings.max_depth), "--model", settings.model,
                "--time", number(properties.keyframed_camera_time(scene) if settings.keyframed_motion
                                 else settings.camera_time),
                "--view", properties.VIEWS[settings.view],
                "--exposure", "auto" if settings.auto_exposure else number(settings.exposure)]
        aovs = [key for key, *_ in properties.AOVS if key in settings.aovs]
        if aovs:
            argv += ["--aov", ",".join(aovs)]
        try:
            return TerrellJob(argv, exr, preview)
        except OSError as e:
            self.report({'ERROR'}, f"Could not run {binary}: {e.strerror}")
            return None

    def _finish(self, context, job):
        rc = job.returncode
        text = bpy.data.texts.get(LOG_TEXT) or bpy.data.texts.new(LOG_TEXT)
        text.from_string(" ".join(job.argv) + "\n" + "\n".join(job.log) + f"\nexit status {rc}\n")

        for w in job.warnings[:MAX_WARNING_REPORTS]:
            self.report({'WARNING'}, f"terrell: {w}")
        if len(job.warnings) > MAX_WARNING_REPORTS:
            self.report({'WARNING'}, f"terrell: {len(job.warnings) - MAX_WARNING_REPORTS} more "
                                     f"warnings in the text '{LOG_TEXT}'")

        if rc in (0, 130) and os.path.exists(job.exr):
            exr = _load_image(EXR_IMAGE, job.exr)
            shown = exr
            if os.path.exists(job.preview):
                preview = _load_image(PREVIEW_IMAGE, job.preview)
                if context.scene.terrell_settings.show == 'PREVIEW':
                    shown = preview
            _show(context, shown)
            self.report({'INFO'}, f"terrell: rendered {job.exr}")
            return {'FINISHED'}

        if job.errors:
            self.report({'ERROR'}, job.errors[-1])
        else:
            last = next((l for l in reversed(job.log) if l.strip()), "")
            self.report({'ERROR'}, f"terrell exited with status {rc}" + (f": {last}" if last else ""))
        return {'CANCELLED'}

    def execute(self, context):
        # Scripts and background mode (blender -b): run to the end, as bpy.ops.render.render does.
        job = self._start(context)
        if job is None:
            return {'CANCELLED'}
        TERRELL_OT_render._running = True
        wm = context.window_manager
        wm.progress_begin(0, 100)
        shown = None
        try:
            while job.poll(timeout=0.2):
                if job.status != shown:
                    shown = job.status
                    wm.progress_update(int(100 * job.fraction))
                    if bpy.app.background:
                        print(shown, flush=True)
        finally:
            # Whatever interrupted the loop (Ctrl-C in a terminal too), terrell keeps its samples.
            job.stop()
            wm.progress_end()
            TERRELL_OT_render._running = False
        return self._finish(context, job)

    def invoke(self, context, event):
        if bpy.app.background:
            return self.execute(context)
        job = self._start(context)
        if job is None:
            return {'CANCELLED'}
        TERRELL_OT_render._running = True
        self._job = job
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.2, window=context.window)
        wm.modal_handler_add(self)
        wm.progress_begin(0, 100)
        context.workspace.status_text_set(job.status)
        return {'RUNNING_MODAL'}

    def modal(self, context, event):
        try:
            return self._modal(context, event)
        except Exception:
            # Never leave a render running and the operator locked behind an error of ours.
            self._job.stop()
            self._end_modal(context)
            raise

    def _modal(self, context, event):
        job = self._job
        if event.type == 'ESC' and event.value == 'PRESS':
            job.stop()
            return {'RUNNING_MODAL'}
        if event.type != 'TIMER':
            return {'PASS_THROUGH'}
        if job.poll():
            context.window_manager.progress_update(int(100 * job.fraction))
            context.workspace.status_text_set(job.status + "  (Esc to stop)")
            return {'PASS_THROUGH'}
        self._end_modal(context)
        return self._finish(context, job)

    def _end_modal(self, context):
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        context.workspace.status_text_set(None)
        TERRELL_OT_render._running = False

    def cancel(self, context):
        # Blender ends modal operators this way when the file is closed or Blender quits.
        self._job.stop()
        self._job.proc.wait()
        self._end_modal(context)
