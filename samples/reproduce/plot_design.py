#!/usr/bin/env python3
"""Pictures of a design study (PNG) from the CSV files of `stereo_uncertainty design` and `point --budget`.

  /usr/bin/python3 samples/reproduce/plot_design.py maps MAPS.csv OUT.png [TITLE]
      the criterion's quantity over the working volume, start and optimized design side by side: for every
      (x, z) of the volume the largest value over y (the --maps-output of `design`: x,y,z,start,optimized);
  /usr/bin/python3 samples/reproduce/plot_design.py budget BUDGET.csv OUT.png [OUTPUT] [TITLE]
      the error budget as a bar chart: each input group's share of the variance of OUTPUT (default z, or the
      measurement) (the CSV of `point --budget FILE.csv` / `measure --budget FILE.csv`).

Needs matplotlib and numpy only, as plot_figures.py.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def maps(src, dst, title):
    rows = read(src)
    xs = sorted({float(r["x"]) for r in rows})
    zs = sorted({float(r["z"]) for r in rows})
    grids = {}
    for key in ("start", "optimized"):
        g = np.full((len(zs), len(xs)), np.nan)
        for r in rows:
            v = float(r[key])
            if not np.isfinite(v):
                continue
            i, j = zs.index(float(r["z"])), xs.index(float(r["x"]))
            g[i, j] = v if np.isnan(g[i, j]) else max(g[i, j], v)
        grids[key] = g
    vmax = np.nanmax([np.nanmax(g) for g in grids.values()])
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5), sharey=True)
    extent = [xs[0], xs[-1], zs[0], zs[-1]]
    for ax, key in zip(axes, ("start", "optimized")):
        g = grids[key]
        im = ax.imshow(g, origin="lower", aspect="auto", extent=extent, vmin=0, vmax=vmax, cmap="viridis",
                       interpolation="bilinear")
        ax.set_title("%s design: max %.4g mm" % (key, np.nanmax(g)))
        ax.set_xlabel("x, mm")
    axes[0].set_ylabel("z, mm")
    fig.colorbar(im, ax=axes, label="criterion (largest over y), mm")
    if title:
        fig.suptitle(title)
    fig.savefig(dst, dpi=110)


def budget(src, dst, output, title):
    rows = [r for r in read(src) if r["group"] not in ("total", "correlation")]
    outputs = [r["output"] for r in rows]
    if output is None:
        output = "z" if "z" in outputs else outputs[-1]
    rows = [r for r in rows if r["output"] == output]
    if not rows:
        sys.exit("plot_design.py: no rows for output '%s' in %s" % (output, src))
    groups = [r["group"] for r in rows]
    shares = [100 * float(r["share"]) for r in rows]
    fig, ax = plt.subplots(figsize=(8, 0.45 * len(groups) + 1.5))
    ax.barh(range(len(groups)), shares, color="tab:blue")
    ax.set_yticks(range(len(groups)))
    ax.set_yticklabels(groups)
    ax.invert_yaxis()
    for i, s in enumerate(shares):
        ax.text(s + 0.5, i, "%.1f%%" % s, va="center")
    ax.set_xlim(0, max(shares) * 1.15 + 1)
    ax.set_xlabel("share of the variance of %s, %%" % output)
    ax.set_title(title or "error budget (linearization)")
    fig.tight_layout()
    fig.savefig(dst, dpi=110)


def main(argv):
    if len(argv) < 4 or argv[1] not in ("maps", "budget"):
        sys.exit(__doc__)
    if argv[1] == "maps":
        maps(argv[2], argv[3], argv[4] if len(argv) > 4 else "")
    else:
        budget(argv[2], argv[3], argv[4] if len(argv) > 4 else None, argv[5] if len(argv) > 5 else "")


if __name__ == "__main__":
    main(sys.argv)
