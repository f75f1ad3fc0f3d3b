# Every image's error bars (docs/physics.md 12): the error a render estimates from itself against
# the error measured against a converged reference, on three shipped scenes (at rest, moving,
# with glass) over 4 ... 1024 spp.
import json
import subprocess

import numpy as np
import pytest

import terrell
from conftest import CORNELL, CUBE, ROOT, cli

MATERIALS = str(ROOT / "data" / "scenes" / "materials.gltf")
SIZE = ["--width", "32", "--height", "24"]


def render(scene, spp, seed, path):
    subprocess.run([cli(), "render", scene, *SIZE, "--spp", str(spp), "--seed", str(seed), "-q",
                    "-o", str(path)], check=True, timeout=600)
    channels, attrs = terrell.read_exr(str(path))
    y = 0.2126 * channels["R"] + 0.7152 * channels["G"] + 0.0722 * channels["B"]  # Rec.709's Y
    return np.asarray(y, dtype=np.float64).ravel(), attrs


def measured_delta_e(reference, test):
    p = subprocess.run([cli(), "compare", str(reference), str(test), "--json"], capture_output=True,
                       text=True, timeout=120)
    return json.loads(p.stdout)["metrics"]["de2000.mean"]


@pytest.mark.parametrize("scene", [CORNELL, CUBE, MATERIALS], ids=["cornell", "cube", "materials"])
def test_estimated_error_agrees_with_the_measured_error(scene, tmp_path):
    ref = tmp_path / "ref.exr"
    y_ref, ref_attrs = render(scene, 8192, 99, ref)
    # The reference's own noise is in every measurement: add its estimate in quadrature.
    ref_de = ref_attrs["terrell:estimatedDeltaE"]
    ref_rms = ref_attrs["terrell:estimatedRelativeRmsY"]
    rows = []
    for spp in [4, 16, 64, 256, 1024]:
        # Four seeds: a single image's RMS error at a few spp is one or two bright pixels.
        de, est_de, ms, est_ms = [], [], [], []
        for seed in range(1, 5):
            path = tmp_path / f"{spp}-{seed}.exr"
            y, attrs = render(scene, spp, seed, path)
            de.append(measured_delta_e(ref, path))
            est_de.append(np.hypot(attrs["terrell:estimatedDeltaE"], ref_de))
            ms.append(np.mean((y - y_ref) ** 2) / np.mean(y_ref) ** 2)
            est_ms.append(attrs["terrell:estimatedRelativeRmsY"] ** 2 + ref_rms ** 2)
        rows.append((spp, np.mean(est_de) / np.mean(de), np.sqrt(np.mean(est_ms) / np.mean(ms))))
    text = "\n".join(f"{s:5d} spp: dE {a:.3f}, rms Y {b:.3f}" for s, a, b in rows)
    print(text)
    for spp, de_ratio, rms_ratio in rows:
        assert 0.75 <= de_ratio <= 1.25, text
        assert 0.75 <= rms_ratio <= 1.25, text


def test_stderr_is_an_array_and_an_aov(tmp_path):
    scene = terrell.Scene.load(CUBE)
    img = terrell.render(scene, width=32, height=18, spp=8, aovs=["stderr"])
    assert img.stderr.shape == (18, 32, 3) and img.stderr.dtype == np.float32
    assert (img.stderr >= 0).all() and img.stderr[..., 1].max() > 0
    assert img.stats["estimated_delta_e"] > 0 and img.stats["estimated_relative_rms_y"] > 0
    assert img.metadata["terrell:estimatedDeltaE"] == pytest.approx(img.stats["estimated_delta_e"])
    img.save(str(tmp_path / "a.exr"), "")
    channels, _ = terrell.read_exr(str(tmp_path / "a.exr"))
    assert np.array_equal(channels["stderr.Y"], img.stderr[..., 1])
    # One sample: no estimate.
    one = terrell.render(scene, width=8, height=8, spp=1)
    assert one.stats["estimated_delta_e"] is None and np.isnan(one.stderr).all()


def statistical(a, b):
    p = subprocess.run([cli(), "compare", str(a), str(b), "--statistical"], capture_output=True,
                       text=True, timeout=120)
    return p.returncode, p.stdout + p.stderr


def render_stderr(scene, spp, seed, path):
    subprocess.run([cli(), "render", scene, *SIZE, "--spp", str(spp), "--seed", str(seed), "--aov", "stderr",
                    "-q", "-o", str(path)], check=True, timeout=600)
    return path


def test_statistical_compare_passes_other_seeds_at_its_false_alarm_rate(tmp_path):
    # 20 pairs that differ only in the seed, at alpha = 0.01: 3 or more false alarms would
    # happen with probability 0.001 if the test kept its promise.
    alarms = 0
    for k in range(20):
        a = render_stderr(CUBE, 64, 2 * k + 1, tmp_path / "a.exr")
        b = render_stderr(CUBE, 64, 2 * k + 2, tmp_path / "b.exr")
        status, out = statistical(a, b)
        assert status in (0, 2), out
        alarms += status == 2
    assert alarms <= 2, f"{alarms} of 20 pairs called different"


def test_statistical_compare_fails_a_render_one_percent_off(tmp_path):
    # The Cornell box with every light 1 % brighter, rendered at another seed.
    scene = json.loads(open(CORNELL).read())
    for m in scene["materials"]:
        emission = m.get("extras", {}).get("terrell", {}).get("emission")
        if emission:
            emission["scale"] *= 1.01
    for light in scene["extensions"]["KHR_lights_punctual"]["lights"]:
        light["intensity"] *= 1.01
    brighter = tmp_path / "cornell-brighter.gltf"
    brighter.write_text(json.dumps(scene))
    a = render_stderr(CORNELL, 1024, 1, tmp_path / "a.exr")
    b = render_stderr(str(brighter), 1024, 2, tmp_path / "b.exr")
    status, out = statistical(a, b)
    assert status == 2, out
    same = render_stderr(CORNELL, 1024, 3, tmp_path / "c.exr")
    status, out = statistical(a, same)
    assert status == 0, out


def test_target_error_renders_until_the_measured_error_is_below_it(tmp_path):
    ref = tmp_path / "ref.exr"
    render(CORNELL, 8192, 99, ref)
    runs = []
    for k in range(2):
        path = tmp_path / f"target{k}.exr"
        subprocess.run([cli(), "render", CORNELL, *SIZE, "--spp", "4096", "--target-error", "1", "--seed", "1",
                        "-q", "-o", str(path)], check=True, timeout=600)
        runs.append(terrell.read_exr(str(path)))
    (channels, attrs), (again, _) = runs
    # Deterministic: the same options give the same image.
    for name in ("R", "G", "B"):
        assert np.array_equal(channels[name], again[name])
    assert attrs["terrell:targetReached"] == 1 and attrs["terrell:targetError"] == 1
    assert attrs["terrell:spp"] < 4096 and attrs["terrell:estimatedDeltaE"] < 1
    # A whole image, not a part: no film state.
    assert not any(name.startswith("terrell.") for name in channels)
    measured = measured_delta_e(ref, tmp_path / "target0.exr")
    assert 0.5 <= measured <= 1.0, (measured, attrs["terrell:spp"])
    # The cap: a target out of reach stops at --spp and says so.
    capped = tmp_path / "capped.exr"
    subprocess.run([cli(), "render", CORNELL, *SIZE, "--spp", "8", "--target-error", "0.01", "-q", "-o",
                    str(capped)], check=True, timeout=600)
    _, capped_attrs = terrell.read_exr(str(capped))
    assert capped_attrs["terrell:targetReached"] == 0 and capped_attrs["terrell:spp"] == 8
