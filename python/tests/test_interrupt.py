# Ctrl-C during terrell.render: SIGINT, sent to the process as a terminal would, stops the render
# between tiles and raises terrell.Interrupted, a KeyboardInterrupt carrying the partial image.
import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from conftest import CUBE

CHILD = textwrap.dedent("""
    import json, sys, time
    import terrell
    scene = terrell.Scene.load(sys.argv[1])
    first = []
    def progress(f):
        if not first:
            first.append(f)
            print("rendering", flush=True)
    # Without a callback no Python code runs during the render: only the waiting thread's own
    # check of the signal handlers can see Ctrl-C.
    with_progress = sys.argv[2] == "progress"
    if not with_progress:
        print("rendering", flush=True)
    start = time.monotonic()
    try:
        terrell.render(scene, width=64, height=36, spp=1 << 16,
                       progress=progress if with_progress else None)
        print(json.dumps({"finished": True}))
    except KeyboardInterrupt as e:
        img = e.image
        print(json.dumps({"type": type(e).__name__, "seconds": time.monotonic() - start,
                          "spp": img.stats["spp"], "interrupted": img.metadata["terrell:interrupted"],
                          "metadata_spp": img.metadata["terrell:spp"],
                          "shape": list(img.rgb.shape), "mean": float(img.rgb.mean())}))
""")


@pytest.mark.parametrize("callback", ["progress", "none"])
def test_ctrl_c_raises_interrupted_with_the_partial_image(callback):
    child = subprocess.Popen([sys.executable, "-c", CHILD, CUBE, callback], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=os.environ)
    try:
        assert child.stdout.readline().strip() == "rendering", child.stderr.read()
        time.sleep(1.0)
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=30)
        stopped = time.monotonic() - sent
    finally:
        child.kill()
    result = json.loads(out.strip().splitlines()[-1])
    assert result.get("type") == "Interrupted", (out, err)
    assert result["interrupted"] == 1
    assert result["spp"] == result["metadata_spp"] < 1 << 16
    assert result["shape"] == [36, 64, 3] and result["mean"] > 0
    assert stopped < 10, stopped
