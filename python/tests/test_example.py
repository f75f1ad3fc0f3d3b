# examples/beta_sweep.py, at a few pixels, so that it keeps working against the module.
import subprocess
import sys

from conftest import ROOT


def test_beta_sweep_prints_its_table(tmp_path):
    p = subprocess.run([sys.executable, str(ROOT / "examples" / "beta_sweep.py"), "--width", "32",
                        "--spp", "4", "--steps", "4"], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.strip().splitlines()
    assert lines[0].split() == ["beta", "x", "y", "Y", "D", "outside", "built", "ms"]
    rows = [list(map(float, line.replace("%", "").split())) for line in lines[1:]]
    assert [r[0] for r in rows] == [0.0, 0.3, 0.6, 0.9]
    # At rest D = 1; crossing the view it falls with speed (transverse Doppler, aberration).
    assert rows[0][4] == 1.0
    assert all(a[4] > b[4] for a, b in zip(rows, rows[1:]))
    # At rest every lookup is inside the glow's data; with speed ever more fall outside it.
    assert rows[0][5] == 0.0
    assert all(a[5] < b[5] for a, b in zip(rows, rows[1:]))
    # After the first speed the floor's BVH is reused: one BVH, the cube's, per render.
    assert [r[6] for r in rows[2:]] == [1, 1]
