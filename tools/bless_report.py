#!/usr/bin/env python3
"""How far a re-blessed regression reference moved, in units of its pixels' noise.

    tools/bless_report.py TERRELL OLD_DIR NEW_DIR [--seeds K]

OLD_DIR and NEW_DIR hold the references before and after `make bless` (the .exr files of
tests/regression/references/). For every case of tests/regression/CMakeLists.txt whose
reference changed, the case is rendered again with TERRELL at seeds 1..K; with the new
reference (seed 0) these give each pixel's standard deviation sigma over seeds, the noise of one
render. The report gives, over the R, G and B values of every pixel, the change new - old in
units of sigma: the mean of |change|/sigma, the largest, and the mean signed change with its
standard error (a bias shows as a mean far from 0 in its standard errors). Two independent
renders of one image differ by sqrt(2) sigma, so |change|/sigma averages 2/sqrt(pi) = 1.13
when the change of arithmetic has decorrelated the paths entirely, less when it has not.
Pixels without noise (sigma = 0 at every seed) must not change at all.
"""
import argparse
import os
import re
import shlex
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def cases():
    """(name, scene, options) of every terrell_regression() in the CMake file."""
    text = open(os.path.join(ROOT, "tests/regression/CMakeLists.txt")).read()
    common = shlex.split(re.search(r"set\(TERRELL_REGRESSION_RENDER ([^)]*)\)", text).group(1))
    for m in re.finditer(r'^terrell_regression\((\S+) (\S+)\s+"([^"]*)"', text, re.M):
        yield m.group(1), m.group(2), common + shlex.split(m.group(3))


def rgb(path, terrell_module):
    channels, _ = terrell_module.read_exr(path)
    return np.stack([np.asarray(channels[c], dtype=np.float64) for c in "RGB"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("terrell")
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--module", default=os.path.join(ROOT, "build"),
                    help="folder of the terrell Python module (to read EXR files)")
    args = ap.parse_args()
    sys.path.insert(0, args.module)
    import terrell as terrell_module

    print("| reference | pixels changed | mean abs change / sigma | largest | mean change / sigma (± s.e.) |")
    print("|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for name, scene, options in cases():
            old = rgb(os.path.join(args.old, name + ".exr"), terrell_module)
            new = rgb(os.path.join(args.new, name + ".exr"), terrell_module)
            if old.shape != new.shape:
                print(f"| {name} | size changed {old.shape} -> {new.shape} | | | |")
                continue
            changed = np.any(old != new, axis=0)
            if not changed.any():
                print(f"| {name} | 0 (bit-identical) | | | |")
                continue
            renders = [new]
            for seed in range(1, args.seeds + 1):
                opts = [o for o in options]
                i = opts.index("--seed")
                opts[i + 1] = str(seed)
                out = os.path.join(tmp, f"{name}-{seed}.exr")
                subprocess.run([args.terrell, "render", scene, *opts, "-q", "-o", out], cwd=ROOT,
                               check=True)
                renders.append(rgb(out, terrell_module))
            sigma = np.std(np.stack(renders), axis=0, ddof=1)
            delta = new - old
            noisy = sigma > 0
            if np.any(delta[~noisy] != 0):
                print(f"| {name} | {int(changed.sum())} of {changed.size} | "
                      f"**{int(np.sum(delta[~noisy] != 0))} values without noise changed** | | |")
                continue
            z = delta[noisy] / sigma[noisy]
            se = np.std(z, ddof=1) / np.sqrt(z.size)
            print(f"| {name} | {int(changed.sum())} of {changed.size} | {np.mean(np.abs(z)):.2f} | "
                  f"{np.max(np.abs(z)):.2f} | {np.mean(z):+.3f} ± {se:.3f} |")


if __name__ == "__main__":
    main()
