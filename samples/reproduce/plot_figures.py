#!/usr/bin/env python3
"""Render the reproduction's figures (PNG) from its CSV files, in the layout of the paper's Fig. 5-10.

  python3 samples/reproduce/plot_figures.py CSV_DIR FIGURE_DIR

Needs nothing but the CSV files (written by reproduce.py, or by your own `stereo_uncertainty sweep`/`point`
runs with the same names), matplotlib and numpy. A figure whose CSV files are missing is skipped.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

SYSTEM_TITLES = {"rig": "two-camera rig (paper-rig)", "endoscope": "prism endoscope (paper-endoscope)"}
METHODS = [("linear", "linearization", "-"), ("unscented", "unscented transform", "--"), ("montecarlo", "Monte Carlo", ":")]
CHI2_2_9545 = -2 * math.log(1 - 0.9545)  # chi2 quantile, 2 degrees of freedom, P = 0.9545


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def have(*paths):
    return all(os.path.exists(p) for p in paths)


def ellipse(cxx, cxz, czz, q):
    """Points of {d : d^T C^-1 d = q} for the 2x2 covariance C."""
    C = np.array([[cxx, cxz], [cxz, czz]])
    w, V = np.linalg.eigh(C)
    t = np.linspace(0, 2 * np.pi, 200)
    circle = np.stack([np.cos(t), np.sin(t)])
    return V @ (np.sqrt(np.maximum(w, 0) * q)[:, None] * circle)


def save(fig, title, dst, name):
    """The figure's title, then the PNG dst/name (100 dpi), and the figure closed."""
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    fig.savefig(os.path.join(dst, name), dpi=100)
    plt.close(fig)


def fig5(src, dst):
    systems = [s for s in SYSTEM_TITLES if have(os.path.join(src, "fig5_%s.csv" % s))]
    if not systems:
        return
    fig, axes = plt.subplots(len(systems), 2, figsize=(10, 4.2 * len(systems)), squeeze=False)
    for i, s in enumerate(systems):
        rows = read(os.path.join(src, "fig5_%s.csv" % s))
        for j, row in enumerate(rows[:2]):
            ax = axes[i][j]
            for key, label, style in METHODS:
                if key + "_cxx" not in row or row["status"] != "ok":
                    continue
                bx, bz = float(row[key + "_bias_x"]), float(row[key + "_bias_z"])
                e = ellipse(float(row[key + "_cxx"]), float(row[key + "_cxz"]), float(row[key + "_czz"]), CHI2_2_9545)
                ax.plot(bx + e[0], bz + e[1], style, label=label)
                ax.plot([bx], [bz], "o", ms=4, color=ax.lines[-1].get_color())
            ax.plot([0], [0], "k+", ms=10, label="true point")
            ax.set_title("%s\n%s point (%.0f, %.0f, %.0f) mm, sigma_p = %g px" %
                         (SYSTEM_TITLES[s], "centre" if j == 0 else "edge", float(row["x"]), float(row["y"]),
                          float(row["z"]), float(row["sigma_p"])), fontsize=9)
            ax.set_xlabel("x - x_true (mm)")
            ax.set_ylabel("z - z_true (mm)")
            ax.axis("equal")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
    save(fig, "Fig. 5: mean and 0.9545 confidence ellipse of (x, z)", dst, "fig5_point_ellipses.png")


def fig6(src, dst):
    systems = [s for s in SYSTEM_TITLES if have(os.path.join(src, "fig6_%s.csv" % s))]
    if not systems:
        return
    fig, axes = plt.subplots(1, len(systems), figsize=(6 * len(systems), 4.5), squeeze=False)
    for i, s in enumerate(systems):
        rows = [r for r in read(os.path.join(src, "fig6_%s.csv" % s)) if r["status"] == "ok"]
        ax = axes[0][i]
        for n, sigma in enumerate(sorted({r["sigma_p"] for r in rows}, key=float)):
            sel = sorted([r for r in rows if r["sigma_p"] == sigma], key=lambda r: float(r["z"]))
            z = [float(r["z"]) for r in sel]
            color = "C%d" % n
            ax.plot(z, [float(r["linear_sigma_z"]) for r in sel], "-", color=color, label="sigma_p = %g px" % float(sigma))
            if "unscented_sigma_z" in sel[0]:
                ax.plot(z, [float(r["unscented_sigma_z"]) for r in sel], "--", color=color)
            if "montecarlo_sigma_z" in sel[0]:
                ax.errorbar(z, [float(r["montecarlo_sigma_z"]) for r in sel],
                            yerr=[2 * float(r["montecarlo_stderr_sigma_z"]) for r in sel], fmt="o", ms=3, color=color)
        # Line styles: one legend entry per method, in black.
        ax.plot([], [], "k-", label="linearization")
        ax.plot([], [], "k--", label="unscented transform")
        ax.errorbar([], [], yerr=[], fmt="ko", ms=3, label="Monte Carlo (+-2 s.e.)")
        ax.set_yscale("log")
        ax.set_xlabel("z (mm)")
        ax.set_ylabel("sigma_z (mm)")
        ax.set_title(SYSTEM_TITLES[s], fontsize=10)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8, loc="lower right")
    save(fig, "Fig. 6: standard deviation of z versus z for several sigma_p (point on the axis)", dst,
         "fig6_sigma_z.png")


def fig7(src, dst):
    systems = [s for s in SYSTEM_TITLES if have(os.path.join(src, "fig7_%s_samples.csv" % s))]
    if not systems:
        return
    fig, axes = plt.subplots(1, len(systems), figsize=(6 * len(systems), 4.2), squeeze=False)
    for i, s in enumerate(systems):
        d2 = np.array([float(r["d2"]) for r in read(os.path.join(src, "fig7_%s_samples.csv" % s))])
        ax = axes[0][i]
        ax.hist(d2, bins=80, range=(0, 20), density=True, alpha=0.6, label="Monte Carlo, %d samples" % len(d2))
        x = np.linspace(0.01, 20, 400)
        ax.plot(x, np.sqrt(x) * np.exp(-x / 2) / math.sqrt(2 * math.pi), "k-", label="chi2 density, 3 d.o.f.")
        ax.set_xlabel("squared Mahalanobis distance of the estimate")
        ax.set_ylabel("probability density")
        ax.set_title(SYSTEM_TITLES[s] + ", edge point", fontsize=10)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    save(fig, "Fig. 7: Monte Carlo Mahalanobis distances against chi2(3)", dst, "fig7_mahalanobis.png")


SEGMENT_TITLES = {"x": "x-segment (-0.5, 0, z) - (0.5, 0, z)", "z": "z-segment (0, 0, z - 0.5) - (0, 0, z + 0.5)"}


def fig8(src, dst):
    segs = [o for o in SEGMENT_TITLES if have(os.path.join(src, "fig8_endoscope_%s.csv" % o))]
    if not segs:
        return
    fig, axes = plt.subplots(len(segs), 2, figsize=(12, 4.5 * len(segs)), squeeze=False)
    for i, o in enumerate(segs):
        rows = read(os.path.join(src, "fig8_endoscope_%s.csv" % o))
        z = np.array([float(r["z"]) for r in rows])
        col = lambda k: np.array([float(r[k]) for r in rows])
        for j, (est, label) in enumerate((("linear", "linearization"), ("unscented", "unscented transform"))):
            ax = axes[i][j]
            m, s = col(est + "_mean"), col(est + "_sigma")
            ax.plot(z, m, "b-", label="E[r] (%s)" % label)
            ax.plot(z, m - 2 * s, "b--", label="E[r] +- 2 sigma_r")
            ax.plot(z, m + 2 * s, "b--")
            ax.plot(z, col("interval_" + est + "_lower"), "r-", label="%s + interval analysis" % label)
            ax.plot(z, col("interval_" + est + "_upper"), "r-")
            ax.plot(z, col("ellipsoid_lower"), "m:", label="exact range over the ellipsoid (UT)")
            ax.plot(z, col("ellipsoid_upper"), "m:")
            ax.plot(z, col("montecarlo_mean"), "ko", ms=3, label="Monte Carlo E[r]")
            ax.plot(z, col("montecarlo_lower"), "k^", ms=4, label="Monte Carlo 0.9545 percentile bounds")
            ax.plot(z, col("montecarlo_upper"), "kv", ms=4)
            if "point_sampling_mean" in rows[0]:
                ax.plot(z, col("point_sampling_mean"), "g-", lw=1, label="point sampling E[r] and percentile bounds")
                ax.plot(z, col("point_sampling_lower"), "g-", lw=1)
                ax.plot(z, col("point_sampling_upper"), "g-", lw=1)
            ax.axhline(1.0, color="gray", lw=0.8)
            ax.set_xlabel("z (mm)")
            ax.set_ylabel("segment length r (mm)")
            ax.set_title("%s, %s" % (SEGMENT_TITLES[o], label), fontsize=9)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7, loc="upper left")
    save(fig, "Fig. 8: 1 mm segment on the endoscope, sigma_p = 0.3 px: estimates and 0.9545 intervals versus z",
         dst, "fig8_segment_intervals.png")


def fig9(src, dst):
    panels = [(o, z) for o in SEGMENT_TITLES for z in (10, 30) if have(os.path.join(src, "fig9_%s_z%g.csv" % (o, z)))]
    if not panels:
        return
    fig, axes = plt.subplots(2, 2, figsize=(11, 8), squeeze=False)
    for n, (o, z) in enumerate(panels):
        rows = read(os.path.join(src, "fig9_%s_z%g.csv" % (o, z)))
        lo = np.array([float(r["lower_edge"]) for r in rows])
        hi = np.array([float(r["upper_edge"]) for r in rows])
        c = np.array([float(r["count"]) for r in rows])
        ax = axes[n // 2][n % 2]
        ax.bar(lo, c / (c.sum() * (hi - lo)), width=hi - lo, align="edge", alpha=0.6, label="Monte Carlo")
        ps = os.path.join(src, "fig9_%s_z%g_point_sampling.csv" % (o, z))
        if have(ps):
            rp = read(ps)
            plo = np.array([float(r["lower_edge"]) for r in rp] + [float(rp[-1]["upper_edge"])])
            pc = np.array([float(r["count"]) for r in rp])
            dens = pc / (pc.sum() * np.diff(plo))
            ax.step(plo, np.append(dens, dens[-1]), where="post", color="g", lw=1.2, label="point sampling")
        ax.axvline(1.0, color="k", lw=1, label="true length")
        ax.set_xlabel("estimated length r^ (mm)")
        ax.set_ylabel("probability density")
        ax.set_title("%s, z = %g mm" % (SEGMENT_TITLES[o], z), fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    save(fig, "Fig. 9: distribution of the estimated segment length (endoscope, sigma_p = 0.3 px)", dst,
         "fig9_segment_histograms.png")


def fig10(src, dst):
    segs = [o for o in SEGMENT_TITLES if have(os.path.join(src, "fig10_endoscope_%s.csv" % o))]
    if not segs:
        return
    fig, axes = plt.subplots(1, len(segs), figsize=(6.5 * len(segs), 4.8), squeeze=False)
    for i, o in enumerate(segs):
        rows = read(os.path.join(src, "fig10_endoscope_%s.csv" % o))
        z = np.array([float(r["z"]) for r in rows])
        ax = axes[0][i]
        kappas = sorted({int(k[1:k.index("_")]) for k in rows[0] if k.startswith("k") and "_" in k})
        for n, k in enumerate(kappas):
            col = lambda f: np.array([float(r["k%d_%s" % (k, f)]) for r in rows])
            color = "C%d" % n
            ax.plot(z, col("mean") + 2 * col("sigma"), "--", color=color, label="kappa = %d: E[r] +- 2 sigma_r" % k)
            ax.plot(z, col("mean") - 2 * col("sigma"), "--", color=color)
            ax.plot(z, col("upper"), "-", color=color, label="  UT + interval analysis")
            ax.plot(z, col("lower"), "-", color=color)
        ax.set_xlabel("z (mm)")
        ax.set_ylabel("segment length r (mm)")
        ax.set_title(SEGMENT_TITLES[o], fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, ncol=2, loc="upper left")
    save(fig, "Fig. 10: the unscented transform with kappa = 0 ... 8 (endoscope, sigma_p = 0.3 px)", dst,
         "fig10_kappa.png")


def fig11(src, dst):
    """The errors of point sampling, the UT and linearization against Monte Carlo on every segment experiment."""
    panels = []
    for o in ("x", "z"):
        for calib in ("", "_calib"):
            path = os.path.join(src, "fig8_endoscope_%s%s.csv" % (o, calib))
            if have(path) and "point_sampling_mean" in read(path)[0]:
                panels.append(("endoscope %s-segment%s" % (o, ", calibration error" if calib else ""), read(path)))
    if not panels:
        return
    what = (("mean", "(E - E_MC) / sigma_MC"), ("sigma", "sigma / sigma_MC - 1 (%)"),
            ("lower", "lower bound error (% of MC width)"), ("upper", "upper bound error (% of MC width)"))
    fig, axes = plt.subplots(len(panels), 4, figsize=(16, 3.2 * len(panels)), squeeze=False)
    for i, (title, rows) in enumerate(panels):
        z = np.array([float(r["z"]) for r in rows])
        col = lambda k: np.array([float(r[k]) for r in rows])
        # The 10^6-sample reference (samples/reproduce/reference) where the CSV has it, else the run's own.
        mc = "reference" if "reference_mean" in rows[0] else "montecarlo"
        mc_m, mc_s, mc_lo, mc_hi = col(mc + "_mean"), col(mc + "_sigma"), col(mc + "_lower"), col(mc + "_upper")
        for j, (f, label) in enumerate(what):
            ax = axes[i][j]
            for key, name, style in (("linear", "linearization", "b-"), ("unscented", "unscented transform", "r--"),
                                     ("point_sampling", "point sampling", "g-o")):
                v = col("%s_%s" % (key, f))
                if f == "mean":
                    y = (v - mc_m) / mc_s
                elif f == "sigma":
                    y = 100 * (v / mc_s - 1)
                else:
                    y = 100 * (v - (mc_lo if f == "lower" else mc_hi)) / (mc_hi - mc_lo)
                ax.plot(z, y, style, ms=3, label=name)
            goal = {"mean": 0.05, "sigma": 3, "lower": 5, "upper": 5}[f]
            ax.axhspan(-goal, goal, color="g", alpha=0.1, label="goal")
            if f == "mean":
                se = col(mc + "_stderr_mean") / mc_s
                ax.fill_between(z, -2 * se, 2 * se, color="gray", alpha=0.3, label="+-2 MC s.e.")
            ax.set_title("%s: %s" % (title, label), fontsize=8)
            ax.set_xlabel("z (mm)")
            ax.grid(alpha=0.3)
            if i == 0 and j == 0:
                ax.legend(fontsize=7)
    fig.suptitle("Fig. 11 (beyond the paper): errors against a 10^6-sample Monte Carlo of point sampling, the UT and linearization "
                 "(1 mm segment, sigma_p = 0.3 px, P = 0.9545)", fontsize=11)
    fig.tight_layout()
    fig.savefig(os.path.join(dst, "fig11_point_sampling_errors.png"), dpi=90)
    plt.close(fig)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    src, dst = sys.argv[1], sys.argv[2]
    os.makedirs(dst, exist_ok=True)
    for f in (fig5, fig6, fig7, fig8, fig9, fig10, fig11):
        f(src, dst)


if __name__ == "__main__":
    main()
