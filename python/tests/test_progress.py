# The progress callback: called on the calling thread with increasing fractions, the last 1;
# what it raises stops the render and propagates.
import threading
import time

import pytest

import terrell
from conftest import CUBE


@pytest.fixture(scope="module")
def cube():
    return terrell.Scene.load(CUBE)


def test_fractions_increase_to_one_on_the_calling_thread(cube):
    seen, threads = [], set()

    def progress(f):
        seen.append(f)
        threads.add(threading.get_ident())

    img = terrell.render(cube, width=64, height=36, spp=256, progress=progress)
    assert img.stats["spp"] == 256
    assert len(seen) >= 2, seen
    assert all(0 < a < b for a, b in zip(seen, seen[1:])), seen
    assert seen[-1] == 1.0
    assert threads == {threading.get_ident()}


def test_an_exception_from_the_callback_stops_the_render_and_propagates(cube):
    calls = []

    def progress(f):
        calls.append(f)
        raise ValueError("enough at %.3f" % f)

    start = time.monotonic()
    with pytest.raises(ValueError, match="^enough at "):
        terrell.render(cube, width=64, height=36, spp=1 << 16, progress=progress)
    # 65,536 spp would take minutes: the render stopped, and the callback was not called again.
    assert time.monotonic() - start < 20
    assert len(calls) == 1


def test_the_interpreter_runs_while_rendering(cube):
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.01)

    t = threading.Thread(target=tick)
    t.start()
    try:
        start = time.monotonic()
        terrell.render(cube, width=64, height=36, spp=1024)
        elapsed = time.monotonic() - start
    finally:
        stop.set()
        t.join()
    # With the GIL held for the whole render, the other thread could not tick meanwhile.
    during = [x for x in ticks if start < x < start + elapsed]
    assert elapsed > 0.2 and len(during) > 0.5 * elapsed / 0.01 * 0.5, (elapsed, len(during))
