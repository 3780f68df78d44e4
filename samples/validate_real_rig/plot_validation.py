#!/usr/bin/env python3
"""Plots the output of validate_real_rig: python3 plot_validation.py OUT_DIR FIGURE.png

Left: the pooled z-scores of the held-out lengths, (L - 1 square) / predicted sigma, with Sigma_k (this
module's calibration covariance) and with OpenCV's diagonal per-camera standard deviations, against N(0, 1).
Right: per held-out pair, the mean length's deviation from one square with +-2 predicted sigma of the mean."""
import csv
import json
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    out, fig_path = sys.argv[1], sys.argv[2]
    lengths = list(csv.DictReader(open(out + "/lengths.csv")))
    pairs = list(csv.DictReader(open(out + "/pairs.csv")))
    summary = json.load(open(out + "/summary.json"))
    z = np.array([float(r["z"]) for r in lengths])
    zc = np.array([float(r["z_control"]) for r in lengths])

    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    bins = np.linspace(-5, 5, 41)
    k, c = summary["sigma_k"], summary["control_opencv_diagonal"]
    a.hist(z, bins, density=True, alpha=0.6,
           label="Σk (jackknife) + σp: robust σ %.2f, |z|<2 %.0f%%" % (k["z_robust_sigma"], 100 * k["fraction_abs_z_below_2"]))
    a.hist(zc, bins, density=True, histtype="step", lw=1.5,
           label="OpenCV diagonal σ + σp: robust σ %.2f" % c["z_robust_sigma"])
    x = np.linspace(-5, 5, 200)
    a.plot(x, np.exp(-x * x / 2) / np.sqrt(2 * np.pi), "k--", label="N(0, 1)")
    a.set_xlabel("z = (length − 1 square) / predicted σ")
    a.set_ylabel("density")
    a.set_title("%d held-out lengths of %d pairs" % (len(z), len(pairs)))
    a.legend(fontsize=8)

    idx = np.arange(len(pairs))
    dev = np.array([float(r["mean_deviation"]) for r in pairs])
    sm = np.array([float(r["sigma_mean"]) for r in pairs])
    b.errorbar(idx, 100 * dev, yerr=200 * sm, fmt="o", capsize=3, label="mean deviation ± 2σ of the mean (predicted)")
    b.axhline(0, color="k", lw=0.8)
    b.set_xticks(idx)
    b.set_xticklabels([r["pair"] for r in pairs])
    b.set_xlabel("held-out pair")
    b.set_ylabel("mean length − 1 square (%)")
    b.set_title("per-pair mean length")
    b.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(fig_path, dpi=110)


if __name__ == "__main__":
    main()
