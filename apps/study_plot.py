#!/usr/bin/python3
"""Charts for `terrell study`: reads the CSV a study wrote, draws PNG + SVG.

Usage:  /usr/bin/python3 apps/study_plot.py KIND RESULTS.csv OUTPREFIX
                         [--cie data/cie1931_2deg_360_830_1nm.csv] [--title TEXT]
Writes OUTPREFIX.png (1600 x 1000 px, 150 dpi) and OUTPREFIX.svg; KIND sweep also writes
OUTPREFIX-contact.png. Exit 0 on success; on bad input (missing file, missing column, bad
number, no rows, missing frame) one line on stderr names the file and the problem, exit 2.
Needs Debian's python3-matplotlib and python3-numpy only (Agg backend, no network).

CSV: a header row, comma separated, '.' decimals, numbers may be nan or inf, text containing
commas quoted ("exact, 1 wavelength"); extra columns are ignored.
  speed-accuracy  series,geometry,doppler,slice_dt,epsilon,spp,wavelengths,seconds,
                  de2000_mean,de2000_p95,spectral_relerr,rgb_relmse,holes,smear,pareto
                  [,de2000_estimated: the render's own estimate of de2000_mean, a third panel]
      A row per render scored against a converged reference; rows of a series form a line
      ordered by spp; pareto = 1 on the Pareto front of (seconds, de2000_mean). Series named
      "snapshot..." (or geometry snapshot) are shaded by slice_dt, "...exact..." solid dark.
  stability       probe,parameter,value,seconds,nonfinite,holes,smear,outside_share,
                  energy_ratio,de2000_mean
      A panel per probe, x = value; parameter "|beta|" is drawn on a reversed log axis of
      1 - |beta|. holes, smear, outside_share are fractions (0..1), drawn as %; nonfinite is
      a pixel count.
  sweep           model,beta,x,y,Y,doppler,frame[,x_se,y_se,Y_se: standard errors, drawn
                  as bars of ±2 of them]
      CIE 1931 xy (and Y) of a pixel region per (model, beta), its mean Doppler factor, and
      `frame`: a PNG preview, absolute or relative to the CSV's folder (empty: none).
      --cie: CIE 1931 2-degree CMFs, columns wavelength (or wavelength_nm), xbar, ybar, zbar;
      default ../data/cie1931_2deg_360_830_1nm.csv from this script's folder.
"""
import argparse
import csv
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker as mticker  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Polygon, Rectangle  # noqa: E402
from matplotlib.text import Text  # noqa: E402
from matplotlib.transforms import Bbox, blended_transform_factory as blend  # noqa: E402

FIGSIZE, DPI = (1600 / 150, 1000 / 150), 150
plt.rcParams.update({"font.size": 9, "axes.grid": True, "grid.alpha": 0.25, "axes.titlesize": 10,
                     "legend.fontsize": 8, "svg.hashsalt": "terrell"})  # stable SVG ids
MARKERS = "osD^vP*Xh<>"
DE = r"$\Delta E_{00}$"


class InputError(Exception):
    """Bad input; the message is the one line printed on stderr."""


def read_table(path, columns, text=(), optional=()):
    """Rows of CSV `path` as dicts. A column is a name or a tuple of accepted names (the key
    is the first); all but the `text` columns are parsed as floats (empty cell: nan). The
    `optional` columns are read when the header has them and are absent from the rows when
    it does not (older CSVs)."""
    try:
        f = open(path, newline="", encoding="utf-8")
    except OSError as e:
        raise InputError(f"{path}: cannot read ({e.strerror})") from None
    with f:
        reader = csv.reader(f)
        header = [h.strip() for h in next(reader, [])]
        index = {}
        for col in columns:
            names = col if isinstance(col, tuple) else (col,)
            found = [n for n in names if n in header]
            if not found:
                raise InputError(f"{path}: missing column '{' or '.join(names)}'")
            index[names[0]] = header.index(found[0])
        for col in optional:
            if col in header:
                index[col] = header.index(col)
        rows = []
        for rec in reader:
            if not any(c.strip() for c in rec):
                continue
            if len(rec) < len(header):
                raise InputError(f"{path}: line {reader.line_num}: {len(rec)} fields, header "
                                 f"has {len(header)}")
            row = {k: rec[i].strip() for k, i in index.items()}
            for k in index.keys() - set(text):
                try:
                    row[k] = float(row[k]) if row[k] else math.nan
                except ValueError:
                    raise InputError(f"{path}: line {reader.line_num}: column '{k}': not a "
                                     f"number: {row[k]!r}") from None
            rows.append(row)
    if not rows:
        raise InputError(f"{path}: no data rows")
    return rows


def group(rows, key):
    """Rows grouped by rows[key], in order of first appearance."""
    out = {}
    for r in rows:
        out.setdefault(r[key], []).append(r)
    return out


def positive(*v):
    return all(math.isfinite(u) and u > 0 for u in v)


def finish(fig, prefix, heading, title):
    fig.suptitle(heading + (f" — {title}" if title else ""), fontsize=12, fontweight="bold")
    fig.savefig(prefix + ".png", dpi=DPI)
    fig.savefig(prefix + ".svg", metadata={"Date": None})
    plt.close(fig)


def label_log(axis, limits):
    """Plain numbers on a log axis, and 2, 5 between decades when it spans few of them."""
    axis.set_major_formatter(mticker.FuncFormatter(lambda v, _: f"{v:g}"))
    if limits[1] / limits[0] < 10**2.5:
        axis.set_minor_locator(mticker.LogLocator(subs=(2, 5)))
        axis.set_minor_formatter(mticker.FuncFormatter(lambda v, _: f"{v:g}"))


# ---------------------------------------------------------------- speed-accuracy
SPEED_COLUMNS = ("series,geometry,doppler,slice_dt,epsilon,spp,wavelengths,seconds,de2000_mean,"
                 "de2000_p95,spectral_relerr,rgb_relmse,holes,smear,pareto").split(",")
OTHER_COLOURS = ["tab:red", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:pink",
                 "tab:olive", "tab:cyan"]


def series_styles(series):
    """'exact' series solid and dark, snapshots a sequential colormap by slice_dt (darker =
    finer), others distinct colours, dashed."""
    snaps = {n: min([r["slice_dt"] for r in rs if positive(r["slice_dt"])] or [math.nan])
             for n, rs in series.items()
             if n.lower().startswith("snapshot") or rs[0]["geometry"].lower() == "snapshot"}
    logs = [math.log(d) for d in snaps.values() if positive(d)]
    lo, hi = (min(logs), max(logs)) if logs else (0, 0)
    styles, n_exact, n_other = {}, 0, 0
    for name in series:
        if name in snaps:
            t = (math.log(snaps[name]) - lo) / (hi - lo) if positive(snaps[name]) and hi > lo \
                else 0.5
            styles[name] = dict(color=plt.get_cmap("Blues")(0.95 - 0.6 * t), lw=1.4, marker="o",
                                ms=4)
        elif "exact" in name.lower():
            styles[name] = dict(color=("black", "0.4", "0.6")[min(n_exact, 2)], lw=2.2, ms=5,
                                marker="os^"[n_exact % 3], zorder=5)
            n_exact += 1
        else:
            styles[name] = dict(color=OTHER_COLOURS[n_other % len(OTHER_COLOURS)], ls="--",
                                lw=1.4, marker=MARKERS[(n_other + 2) % len(MARKERS)], ms=5)
            n_other += 1
    return styles


def plot_estimate_honesty(ax, series, styles):
    """Each render's own estimate of its mean ΔE against the ΔE measured against the
    reference: on the diagonal where the estimate is honest (it measures noise, so a model's
    bias shows as points to the right of it)."""
    lo, hi = math.inf, 0
    for sname, rs in series.items():
        ok = [(r["de2000_mean"], r["de2000_estimated"]) for r in rs
              if positive(r["de2000_mean"], r["de2000_estimated"])]
        if ok:
            style = dict(styles[sname], ls="none")
            ax.plot(*zip(*ok), **style)
            lo, hi = min(lo, *(min(p) for p in ok)), max(hi, *(max(p) for p in ok))
    if hi > 0:
        line = np.array([lo / 1.5, hi * 1.5])
        ax.plot(line, line, color="0.3", lw=1, ls="-", zorder=1)
        ax.fill_between(line, line * 0.75, line * 1.25, color="0.85", zorder=0)
        ax.text(0.03, 0.95, "grey: estimate within ±25 % of the measurement", transform=ax.transAxes,
                fontsize=7, color="0.3", va="top")
    ax.set(xscale="log", yscale="log", xlabel=f"measured {DE} mean (log)",
           ylabel=f"estimated {DE} mean, from the render alone (log)",
           title="(c) its own error estimate: honest?")


def plot_speed_accuracy(rows, prefix, title, csv_path, cie_path):
    series = {n: sorted(rs, key=lambda r: (r["spp"], r["seconds"]))
              for n, rs in group(rows, "series").items()}
    styles = series_styles(series)
    fig = plt.figure(figsize=FIGSIZE, layout="constrained")
    estimated = "de2000_estimated" in rows[0]
    gs = fig.add_gridspec(2, 3 if estimated else 2, height_ratios=[1, 0.12])
    panels = [("de2000_mean", f"CIEDE2000 {DE}, image mean (log)", "(a) colour error"),
              ("spectral_relerr", "spectral relative error ‖S − S$_{ref}$‖$_2$ / ‖S$_{ref}$‖$_2$"
               " (log)", "(b) spectral error")]
    legend, notes = {}, []
    for col, (metric, ylabel, name) in enumerate(panels):
        ax = fig.add_subplot(gs[0, col], sharex=fig.axes[0] if col else None)
        skipped = 0
        for sname, rs in series.items():
            ok = [(r["seconds"], r[metric], r["spp"]) for r in rs if positive(r["seconds"],
                                                                              r[metric])]
            skipped += len(rs) - len(ok)
            if ok:
                legend[sname], = ax.plot(*list(zip(*ok))[:2], **styles[sname])
            if ok and "exact" in sname.lower():  # spp at the ends of the exact lines
                for (s, v, spp), d, ha in ((ok[0], 5, "left"), (ok[-1], -5, "right")):
                    ax.annotate(f"{spp:g} spp", (s, v), xytext=(d, d), ha=ha, va="center",
                                textcoords="offset points", fontsize=6.5,
                                color=styles[sname]["color"])
        if metric == "de2000_mean":
            front = sorted((r["seconds"], r[metric]) for r in rows
                           if r["pareto"] == 1 and positive(r["seconds"], r[metric]))
            if front:
                step, = ax.step(*zip(*front), where="post", color="gold", lw=5, alpha=0.55,
                                zorder=1)
                ring = ax.scatter(*zip(*front), s=110, fc="none", ec="black", lw=1.1, zorder=6)
                legend[f"Pareto front (time, {DE})"] = (step, ring)
            ax.axhline(1.0, color="0.3", ls=":", lw=1.2, zorder=2)
            ax.text(0.01, 1.0, f"{DE} = 1, just noticeable", fontsize=7, color="0.3",
                    va="bottom", transform=blend(ax.transAxes, ax.transData))
        ax.set(xscale="log", yscale="log", xlabel="render time (s, log)", ylabel=ylabel,
               title=name)
        label_log(ax.yaxis, ax.get_ylim())
        label_log(ax.xaxis, ax.get_xlim())
        if skipped:
            notes.append(f"{name[:3]} {skipped} point(s) not shown: metric not finite or ≤ 0")
    if estimated:
        plot_estimate_honesty(fig.add_subplot(gs[0, 2]), series, styles)
    ax = fig.add_subplot(gs[1, :])  # the legend in a row of its own never hides data
    ax.axis("off")
    ax.legend(list(legend.values()), list(legend), loc="upper center", ncol=5, frameon=False)
    ax.text(0, 0, "    ".join(notes), transform=ax.transAxes, fontsize=7, color="0.35")
    finish(fig, prefix, "Speed against accuracy", title)


# ---------------------------------------------------------------- stability
STABILITY_COLUMNS = ("probe,parameter,value,seconds,nonfinite,holes,smear,outside_share,"
                     "energy_ratio,de2000_mean").split(",")
METRICS = [  # column, label, y axis, scale, colour, line style, marker
    ("energy_ratio", "energy ratio", "ratio", 1, "tab:green", "-", "o"),
    ("de2000_mean", f"{DE} mean", "de", 1, "tab:blue", "-", "s"),
    ("holes", "holes (%)", "pct", 100, "tab:orange", "--", "v"),
    ("smear", "smear (%)", "pct", 100, "tab:purple", "--", "^"),
    ("outside_share", "outside share (%)", "pct", 100, "tab:brown", ":", "D")]
AXIS_LABELS = {"ratio": "energy ratio (1 = conserved)", "de": f"{DE} mean",
               "pct": "share of pixels (%)"}
NONFINITE = "non-finite pixels (count, red)"


def value_axis(ax, parameter, values):
    """Set the x scale for `parameter`; returns the values as plotted."""
    v = np.asarray(values, float)
    if parameter.strip().lower() in {"|beta|", "beta", "|β|", "β"}:
        x = np.maximum(1.0 - np.abs(v), 1e-12)  # 1 - |beta| on a reversed log axis
        ax.set_xscale("log")
        ax.invert_xaxis()
        inside = [b for b in (0, 0.5, 0.9, 0.99, 0.999, 0.9999, 0.99999, 0.999999)
                  if x.min() * 0.999 <= 1 - b <= x.max() * 1.001]
        ticks = [1 - b for b in inside if b != 0.5 or len(inside) < 4]
        ax.xaxis.set_major_locator(mticker.FixedLocator(ticks))
        ax.xaxis.set_major_formatter(mticker.FuncFormatter(lambda t, _: f"{1 - t:.6g}"))
        ax.xaxis.set_minor_locator(mticker.NullLocator())
        ax.tick_params(axis="x", labelrotation=30)
        ax.set_xlabel(f"{parameter}  (axis: 1 − |β|, log, reversed)")
        return x
    fin = v[np.isfinite(v)]
    pos = fin[fin > 0]
    wide = pos.size > 1 and pos.max() / pos.min() >= 100
    if wide and fin.min() == 0:  # a baseline at 0 beside decades of values: symmetric log
        ax.set_xscale("symlog", linthresh=pos.min())
        ax.set_xlabel(parameter + " (symmetric log)")
    else:
        wide = wide and fin.min() > 0
        ax.set_xscale("log" if wide else "linear")
        ax.set_xlabel(parameter + (" (log)" if wide else ""))
    return v


def plot_probe(ax, probe, rows, legend):
    rows = sorted(rows, key=lambda r: r["value"])
    x = value_axis(ax, " / ".join(dict.fromkeys(r["parameter"] for r in rows)),
                   [r["value"] for r in rows])
    ax.set_title(probe, fontweight="bold", pad=16)
    axes, zero, nan_only = {}, [], []
    for key, label, grp, scale, colour, ls, marker in METRICS:
        y = np.array([r[key] for r in rows]) * scale
        fin = np.isfinite(y)
        if not fin.any() or np.all(y[fin] == 0):
            (zero if fin.any() else nan_only).append(label)
            continue
        if grp not in axes:  # first y axis on the left, then twins on the right
            a = axes[grp] = ax if not axes else ax.twinx()
            if len(axes) == 3:
                a.spines["right"].set_position(("outward", 52))
            a.set_ylabel(AXIS_LABELS[grp], color=colour if grp != "pct" else "black")
            a.ticklabel_format(axis="y", useOffset=False)
            a.grid(a is ax)
            if grp == "ratio":
                a.axhline(1.0, color=colour, ls=":", lw=1)
        axes[grp].plot(x[fin], y[fin], color=colour, ls=ls, marker=marker, ms=4, lw=1.4)
        legend.setdefault(label, plt.Line2D([], [], color=colour, ls=ls, marker=marker, ms=4))
    if not axes:
        ax.set_yticks([])
    nonfinite = np.array([r["nonfinite"] for r in rows])
    bad = np.isfinite(nonfinite) & (nonfinite > 0)
    if bad.any():  # red crosses on the top edge, with the count
        top = blend(ax.transData, ax.transAxes)
        ax.scatter(x[bad], np.ones(bad.sum()), marker="X", s=45, color="red", transform=top,
                   zorder=10, clip_on=False)
        for xi, n in zip(x[bad], nonfinite[bad]):
            right = ax.transAxes.inverted().transform(ax.transData.transform((xi, 1)))[0] > 0.8
            ax.annotate(f"{n:g}", (xi, 1), xycoords=top, xytext=(-6 if right else 6, -1),
                        textcoords="offset points", ha="right" if right else "left", va="top",
                        color="red", fontsize=7)
        legend.setdefault(NONFINITE, plt.Line2D([], [], color="red", marker="X", ls="none"))
    else:
        zero.append("non-finite")
    note = "; ".join(([f"all zero: {', '.join(zero)}"] if zero else [])
                     + ([f"no finite values: {', '.join(nan_only)}"] if nan_only else []))
    # Kept out of the layout (a note wider than its panel would squeeze the plot to nothing).
    note = ax.annotate(note, (0.5, 1), xycoords="axes fraction", xytext=(0, 4), fontsize=7,
                       textcoords="offset points", ha="center", va="bottom", color="0.35")
    note.set_in_layout(False)


def plot_stability(rows, prefix, title, csv_path, cie_path):
    probes = group(rows, "probe")
    # Two columns up to six probes: each panel carries up to three y axes and needs the width.
    ncols = 2 if len(probes) <= 6 else 3
    nrows = math.ceil(len(probes) / ncols)
    spare = nrows * ncols > len(probes)  # an empty grid slot takes the legend
    fig = plt.figure(figsize=(FIGSIZE[0], FIGSIZE[1] * max(1.0, nrows / 2.4)), layout="constrained")
    fig.get_layout_engine().set(w_pad=0.05, wspace=0.08)
    gs = fig.add_gridspec(nrows + (not spare), ncols,
                          height_ratios=[1] * nrows + ([] if spare else [0.15]))
    legend = {}
    for i, (probe, rs) in enumerate(probes.items()):
        plot_probe(fig.add_subplot(gs[i // ncols, i % ncols]), probe, rs, legend)
    ax = fig.add_subplot(gs[nrows - 1, len(probes) % ncols:] if spare else gs[nrows, :])
    ax.axis("off")
    names = sorted(legend, key=[m[1] for m in METRICS + [(0, NONFINITE)]].index)
    ax.legend([legend[n] for n in names], names, loc="center", frameon=False,
              ncol=1 if spare else 6, title="metrics")
    finish(fig, prefix, "Stability probes", title)


# ---------------------------------------------------------------- sweep
SWEEP_COLUMNS = ["model", "beta", "x", "y", "Y", "doppler", "frame"]
D65 = (0.31271, 0.32902)
LABELLED_T = (1500, 2000, 3000, 4000, 6500, 10000)
MODEL_COLOURS = ["#111111", "#c2185b", "#1565c0", "#2e7d32", "#ef6c00"]


def read_cie(path):
    rows = read_table(path, [("wavelength", "wavelength_nm"), "xbar", "ybar", "zbar"])
    return {k: np.array([r[k] for r in rows]) for k in ("wavelength", "xbar", "ybar", "zbar")}


def to_xy(X, Y, Z):
    return X / (X + Y + Z), Y / (X + Y + Z)


def planckian_locus(cie, temps):
    """xy of blackbodies at `temps` (K): Planck's law integrated against the CMFs."""
    lam, t = cie["wavelength"][None, :] * 1e-9, np.asarray(temps, float)[:, None]
    spd = 3.741771852e-16 / lam**5 / np.expm1(1.438776877e-2 / (lam * t))
    return to_xy(*(spd @ cie[k] for k in ("xbar", "ybar", "zbar")))


def fill_image(extent, n):
    """Light approximate sRGB colours of the chromaticities in extent (x0, x1, y0, y1)."""
    x, y = np.meshgrid(np.linspace(*extent[:2], n), np.maximum(np.linspace(*extent[2:], n), 1e-4))
    m = np.array([[3.2406, -1.5372, -0.4986], [-0.9689, 1.8758, 0.0415], [0.0557, -0.2040, 1.0570]])
    rgb = np.clip(np.stack([x / y, np.ones_like(x), (1 - x - y) / y], -1) @ m.T, 0, None)
    rgb /= np.maximum(rgb.max(-1, keepdims=True), 1e-9)
    return 0.68 + 0.32 * np.where(rgb <= 0.0031308, 12.92 * rgb, 1.055 * rgb ** (1 / 2.4) - 0.055)


def below(d):
    """Unit normal to direction d that points down."""
    n = np.array([-d[1], d[0]]) / (np.hypot(*d) or 1)
    return -n if n[1] > 0 else n


def place_labels(ax, labels, obstacles):
    """Annotate each (xy, text, colour, normal) at the first of a few offsets around +-normal
    whose text stays in the axes and overlaps no text and no point of `obstacles`."""
    ax.figure.canvas.draw()  # settle the layout: data -> display is final
    rend, px, frame = ax.figure.canvas.get_renderer(), ax.figure.dpi / 72, ax.get_window_extent()
    taken = [Bbox.from_bounds(u - 3 * px, v - 3 * px, 6 * px, 6 * px)
             for u, v in ax.transData.transform(obstacles)] + [t.get_window_extent(rend)
                                                                 for t in ax.texts]
    tries = [(d, side, a) for d in (8, 15, 24) for side in (1, -1) for a in (0, .5, -.5, 1, -1)]
    for xy, text, colour, (nx, ny) in labels:
        for dist, side, turn in tries:
            c, s = math.cos(turn), math.sin(turn)
            v = dist * side * np.array([c * nx - s * ny, s * nx + c * ny])
            t = ax.annotate(text, xy, xytext=v, textcoords="offset points", fontsize=7,
                            color=colour, zorder=8, bbox=dict(fc="white", ec="none", alpha=0.7,
                                                               pad=0.4),
                            ha="left" if v[0] > 2 else "right" if v[0] < -2 else "center",
                            va="bottom" if v[1] > 2 else "top" if v[1] < -2 else "center",
                            arrowprops=dict(arrowstyle="-", color=colour, lw=0.5, alpha=0.6,
                                            shrinkA=0, shrinkB=3) if dist > 8 else None)
            t.set_in_layout(False)
            t.update_positions(rend)
            box = Text.get_window_extent(t, rend)
            fits = frame.contains(box.x0, box.y0) and frame.contains(box.x1, box.y1)
            if fits and not any(box.overlaps(b) for b in taken) or (dist, side, turn) == tries[-1]:
                break
            t.remove()
        taken.append(box)


def draw_diagram(ax, cie, extent, detail):
    """Spectral locus (filled), Planckian locus, D65; returns temperature labels to place."""
    lx, ly = to_xy(cie["xbar"], cie["ybar"], cie["zbar"])
    locus = Polygon(np.column_stack([lx, ly]), closed=True, fc="none", ec="0.15", lw=1.2)
    ax.add_patch(locus)
    w, h = extent[1] - extent[0], extent[3] - extent[2]
    big = (extent[0] - w / 2, extent[1] + w / 2, extent[2] - h / 2, extent[3] + h / 2)
    ax.imshow(fill_image(big, 500), extent=big, origin="lower", interpolation="bilinear",
              zorder=0, aspect="auto").set_clip_path(locus)
    for wl in (470, 480, 490, 500, 520, 540, 560, 580, 600, 620, 700):
        i = int(np.argmin(np.abs(cie["wavelength"] - wl)))
        ax.annotate(f"{wl}", (lx[i], ly[i]), xytext=(40 * (lx[i] - D65[0]), 40 * (ly[i] - D65[1])),
                    textcoords="offset points", fontsize=6.5, color="0.3", ha="center",
                    va="center")
    ax.plot(*planckian_locus(cie, np.geomspace(1000, 25000, 300)), color="0.25", lw=1.0,
            zorder=2, label="Planckian locus 1000–25000 K")
    ax.plot(*D65, marker="*", ms=11, color="white", mec="black", zorder=7, ls="none",
            label="D65 white point")
    ax.set(xlim=extent[:2], ylim=extent[2:], xlabel="CIE 1931 chromaticity x",
           ylabel="CIE 1931 chromaticity y", aspect="equal")
    if not detail:
        return []
    (tx, ty), (nx, ny) = (planckian_locus(cie, np.array(LABELLED_T) * f) for f in (1, 1.02))
    ax.plot(tx, ty, "o", color="0.25", ms=3, zorder=2)
    return [((a, b), f"{t} K", "0.25", below((c - a, d - b)))
            for t, a, b, c, d in zip(LABELLED_T, tx, ty, nx, ny)]


def draw_trajectories(ax, models, detail):
    """A line per model; with detail, arrows and beta labels (returned, to be placed)."""
    labels = []
    for k, (model, rs) in enumerate(models.items()):
        c = MODEL_COLOURS[k % len(MODEL_COLOURS)]
        rs = [r for r in rs if math.isfinite(r["x"]) and math.isfinite(r["y"])]
        if not rs:
            continue
        pts = np.array([(r["x"], r["y"]) for r in rs])
        if detail and "x_se" in rs[0]:  # ±2 standard errors of the region's chromaticity
            ax.errorbar(*pts.T, xerr=[2 * r["x_se"] for r in rs], yerr=[2 * r["y_se"] for r in rs],
                        fmt="none", ecolor=c, elinewidth=0.9, capsize=2, zorder=4)
        ax.plot(*pts.T, color=c, lw=1.6 if detail else 1.0, zorder=5, mec="white", mew=0.6,
                marker=MARKERS[k % len(MARKERS)], ms=5 if detail else 2,
                label=f"{model} (β {rs[0]['beta']:g} … {rs[-1]['beta']:g}, "
                      f"D {np.nanmin([r['doppler'] for r in rs]):.2g} … "
                      f"{np.nanmax([r['doppler'] for r in rs]):.2g})")
        if not detail:
            continue
        for i in range(0, len(pts) - 1, max(1, (len(pts) - 1) // 6)):
            a, b = pts[i], pts[i + 1]
            ax.annotate("", xy=a + 0.62 * (b - a), xytext=a + 0.38 * (b - a), zorder=6,
                        arrowprops=dict(arrowstyle="-|>", color=c, lw=1.2, mutation_scale=12))
        picks = set(np.linspace(0, len(pts) - 1, min(len(pts), 5)).round().astype(int))
        zero = [i for i, r in enumerate(rs) if r["beta"] == 0]
        if zero:  # label beta = 0 in place of the nearest pick
            picks = (picks - {min(picks, key=lambda i: abs(i - zero[0]))}) | {zero[0]}
        for i in sorted(picks):
            d = pts[min(i + 1, len(pts) - 1)] - pts[max(i - 1, 0)] if len(pts) > 1 else (1, 0)
            labels.append((pts[i], f"β={rs[i]['beta']:g}", c, below(d) * (1 if k % 2 else -1)))
    return labels


def load_frame(csv_path, frame):
    """The image of a `frame` cell (relative to the CSV's folder), None if empty."""
    if not frame:
        return None
    path = os.path.join(os.path.dirname(os.path.abspath(csv_path)), frame)
    if not os.path.isfile(path):
        raise InputError(f"{csv_path}: column 'frame': no such file: {path}")
    try:
        return mpimg.imread(path)
    except (OSError, ValueError, SyntaxError) as e:
        raise InputError(f"{csv_path}: column 'frame': cannot read {path} ({e})") from None


def plot_contact(models, prefix, title):
    betas = sorted({r["beta"] for rs in models.values() for r in rs})
    images = [r["image"] for rs in models.values() for r in rs if r["image"] is not None]
    aspect = images[0].shape[0] / images[0].shape[1] if images else 0.75
    cell = min(1.8, 15.0 / len(betas))
    fig, axes = plt.subplots(len(models), len(betas), squeeze=False, layout="constrained",
                             figsize=(0.6 + cell * len(betas),
                                      0.7 + (cell * aspect + 0.3) * len(models)))
    for ax_row, (model, rs) in zip(axes, models.items()):
        by_beta = {r["beta"]: r for r in rs}
        for j, (ax, beta) in enumerate(zip(ax_row, betas)):
            ax.set(xticks=[], yticks=[], box_aspect=aspect, title=f"β = {beta:g}")
            ax.grid(False)
            r = by_beta.get(beta)
            if r is not None and r["image"] is not None:
                ax.imshow(r["image"], aspect="auto")
            else:
                ax.set_facecolor("0.92")
                ax.text(0.5, 0.5, "not rendered" if r is None else "no frame", ha="center",
                        va="center", transform=ax.transAxes, fontsize=7, color="0.4")
            if j == 0:
                ax.set_ylabel(model, fontsize=9, fontweight="bold")
    fig.suptitle("Frames by β" + (f" — {title}" if title else ""), fontsize=11,
                 fontweight="bold")
    fig.savefig(prefix + "-contact.png", dpi=DPI)
    plt.close(fig)


def plot_sweep(rows, prefix, title, csv_path, cie_path):
    cie = read_cie(cie_path)
    for r in rows:
        r["image"] = load_frame(csv_path, r["frame"])
    models = {m: sorted(rs, key=lambda r: r["beta"]) for m, rs in group(rows, "model").items()}
    fig, (full, zoom) = plt.subplots(1, 2, figsize=FIGSIZE, layout="constrained",
                                     gridspec_kw=dict(width_ratios=[1, 1.25]))
    draw_diagram(full, cie, (0.0, 0.8, 0.0, 0.9), detail=False)
    draw_trajectories(full, models, detail=False)
    pts = np.array([(r["x"], r["y"]) for r in rows] + [D65])
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    mid, half = (pts.min(0) + pts.max(0)) / 2, max(0.03, *(pts.max(0) - pts.min(0)) * 0.6)
    ext = (mid[0] - half, mid[0] + half, mid[1] - half, mid[1] + half)
    full.add_patch(Rectangle((ext[0], ext[2]), 2 * half, 2 * half, fill=False, ec="0.2", ls="--",
                             lw=0.8, zorder=8))
    full.set_title("(a) CIE 1931 xy chromaticity diagram")
    full.legend(loc="upper right", framealpha=0.9)
    labels = draw_diagram(zoom, cie, ext, detail=True) + draw_trajectories(zoom, models, True)
    bars = "; bars: ±2 s.e." if "x_se" in rows[0] else ""
    zoom.set_title(f"(b) detail (dashed square in a); arrows: increasing β{bars}")
    heading = "Colour of a region against β"
    fig.suptitle(heading + (f" — {title}" if title else ""), fontsize=12, fontweight="bold")
    tmarks = np.column_stack(planckian_locus(cie, LABELLED_T))
    place_labels(zoom, labels, np.vstack([pts, tmarks]))
    finish(fig, prefix, heading, title)
    plot_contact(models, prefix, title)


# ---------------------------------------------------------------- main
KINDS = {"speed-accuracy": (SPEED_COLUMNS, ("series", "geometry", "doppler"), plot_speed_accuracy,
                            ("de2000_estimated",)),
         "stability": (STABILITY_COLUMNS, ("probe", "parameter"), plot_stability, ()),
         "sweep": (SWEEP_COLUMNS, ("model", "frame"), plot_sweep, ("x_se", "y_se", "Y_se"))}


class Parser(argparse.ArgumentParser):
    def error(self, message):  # one line and exit 2, like the input errors
        print(f"study_plot: {message} (see --help)", file=sys.stderr)
        sys.exit(2)


def main(argv):
    here = os.path.dirname(os.path.abspath(__file__))
    p = Parser(description="Charts for terrell study results (see the top of this file).")
    p.add_argument("kind", choices=list(KINDS))
    p.add_argument("results", help="the study's CSV")
    p.add_argument("outprefix", help="writes OUTPREFIX.png and OUTPREFIX.svg")
    p.add_argument("--cie", help="CIE 1931 2-degree colour matching functions (sweep)")
    p.add_argument("--title", default="", help="scene name for the titles")
    a = p.parse_args(argv)
    a.cie = a.cie or os.path.join(here, "..", "data", "cie1931_2deg_360_830_1nm.csv")
    columns, text, plot, optional = KINDS[a.kind]
    try:
        rows = read_table(a.results, columns, text, optional)
        os.makedirs(os.path.dirname(os.path.abspath(a.outprefix)), exist_ok=True)
        plot(rows, a.outprefix, a.title, a.results, a.cie)
    except InputError as e:
        print(f"study_plot: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
