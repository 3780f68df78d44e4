#!/usr/bin/env python3
"""Reproduce the experiments of section 3 of Gorevoy, Kolyuchkin & Machikhin (2018) on the built-in systems.

Runs the stereo_uncertainty tool to write one CSV per figure into OUT (default out/reproduction), prints a
compact table per experiment (ours beside the paper's statements), and renders the figures with
plot_figures.py. Monte Carlo sample counts are reduced from the paper's 10^5 where a figure has many cells
(see SAMPLES below); every figure states its counts.

  python3 samples/reproduce/reproduce.py --tool build/bin/stereo_uncertainty [--out DIR] [--figures DIR]
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))

# Monte Carlo samples per cell: the single-point figures use the paper's 10^5; the sweeps 2*10^4 (sigma has a
# relative standard error of 1/sqrt(2n) = 0.5%, reported beside every comparison).
SAMPLES = {"fig5": 100000, "fig6": 20000, "fig7": 100000}

SYSTEMS = {
    # name: (calib, z of Fig. 5/7, sigma_p of Fig. 5/7, z range of Fig. 6, sigma_p values of Fig. 6)
    "rig": ("paper-rig", 2500, 1.0, "1000:3000:250", "0.1,0.3,0.5,1"),
    "endoscope": ("paper-endoscope", 30, 0.3, "10:40:2.5", "0.1,0.3,0.5,1"),
}


def run(tool, *args):
    cmd = [tool] + [str(a) for a in args]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("reproduce: '%s' failed: %s" % (" ".join(cmd), r.stderr.strip()))
    return r.stdout


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def fnum(row, key):
    return float(row[key])


def points_experiments(tool, out):
    """Fig. 5-7: the error of points. Returns the summary rows for the table."""
    summary = []
    for name, (calib, z5, s5, zrange, sigmas) in SYSTEMS.items():
        f5 = os.path.join(out, "fig5_%s.csv" % name)
        run(tool, "sweep", "--calib", calib, "--z", z5, "--x-frac", "0,0.8", "--sigma-p", s5, "--method", "all",
            "--samples", SAMPLES["fig5"], "--output", f5)
        f6 = os.path.join(out, "fig6_%s.csv" % name)
        run(tool, "sweep", "--calib", calib, "--z", zrange, "--x-frac", "0", "--sigma-p", sigmas, "--method", "all",
            "--samples", SAMPLES["fig6"], "--output", f6)
        # Fig. 7: the edge point of Fig. 5, its Monte Carlo estimates and their Mahalanobis distances.
        edge = [r for r in read_csv(f5)][1]
        f7 = os.path.join(out, "fig7_%s_samples.csv" % name)
        j7 = os.path.join(out, "fig7_%s.json" % name)
        run(tool, "point", "--calib", calib, "--point=%s,%s,%s" % (edge["x"], edge["y"], edge["z"]), "--sigma-p", s5,
            "--method", "montecarlo", "--samples", SAMPLES["fig7"], "--output", j7, "--samples-output", f7)
        mc7 = json.load(open(j7))["methods"]["montecarlo"]

        # Methods vs Monte Carlo: the largest relative sigma difference over Fig. 5's points and Fig. 6's grid at
        # the paper's sigma_p, and separately over all of Fig. 6's sigma_p (beyond the paper).
        def compare(rows):
            # Each method's largest |sigma / sigma_MC - 1| (with the row), and the largest |difference| in units of
            # the Monte Carlo standard error (what tells a real difference from Monte Carlo noise).
            worst = {"linear": (0.0, None), "unscented": (0.0, None)}
            inse = {"linear": 0.0, "unscented": 0.0}
            sq = {"linear": [0.0, 0], "unscented": [0.0, 0]}  # for the RMS of the differences in standard errors
            se, bias = 0.0, (0.0, None)
            for row in rows:
                if row["status"] != "ok":
                    continue
                for axis in "xyz":
                    mc = fnum(row, "montecarlo_sigma_" + axis)
                    se = max(se, fnum(row, "montecarlo_stderr_sigma_" + axis) / mc)
                    for m in worst:
                        d = abs(fnum(row, "%s_sigma_%s" % (m, axis)) / mc - 1)
                        if d > worst[m][0]:
                            worst[m] = (d, row)
                        z = d * mc / fnum(row, "montecarlo_stderr_sigma_" + axis)
                        inse[m] = max(inse[m], z)
                        sq[m][0] += z * z
                        sq[m][1] += 1
                b = abs(fnum(row, "montecarlo_bias_z")) / fnum(row, "z")
                if b > bias[0]:
                    bias = (b, row)
            rms = {m: math.sqrt(sq[m][0] / max(1, sq[m][1])) for m in sq}
            return worst, se, bias, inse, rms

        six = read_csv(f6)
        paper = [r for r in six if float(r["sigma_p"]) == s5] + read_csv(f5)
        worst, se, bias, inse, rms = compare(paper)
        summary.append((name, "methods differ < 1%% for points (sigma vs Monte Carlo, sigma_p = %g px)" % s5,
                        "largest: linearization %.2f%%, UT %.2f%% (MC s.e. <= %.2f%%); in MC s.e.: largest %.1f / %.1f, "
                        "RMS %.2f / %.2f (1 = MC noise)" %
                        (100 * worst["linear"][0], 100 * worst["unscented"][0], 100 * se, inse["linear"],
                         inse["unscented"], rms["linear"], rms["unscented"])))
        summary.append((name, "bias below 0.1%% of z (sigma_p = %g px)" % s5,
                        "largest Monte Carlo |bias z| / z = %.3f%%" % (100 * bias[0])))
        worst, se, bias, inse, rms = compare(six)
        where = lambda r: "z = %g mm, sigma_p = %g px" % (float(r["z"]), float(r["sigma_p"])) if r else "-"
        summary.append((name, "(beyond the paper) all sigma_p of Fig. 6, up to 1 px",
                        "largest: linearization %.2f%% (%s), UT %.2f%%; RMS in MC s.e. %.2f / %.2f; bias %.3f%% of z (%s)" %
                        (100 * worst["linear"][0], where(worst["linear"][1]), 100 * worst["unscented"][0],
                         rms["linear"], rms["unscented"], 100 * bias[0], where(bias[1]))))
        summary.append((name, "Mahalanobis distances follow chi2(3) (Fig. 7)",
                        "KS %.4f, 1%% critical value %.4f (%d samples)" %
                        (mc7["ks_statistic"], mc7["ks_critical_1pct"], mc7["samples"])))
    return summary


SEG_SAMPLES = 20000
ENDO_Z = [10 + 2.5 * i for i in range(13)]
KAPPAS = [0, 2, 4, 6, 8]
METHOD_KEYS = ["linear", "unscented", "montecarlo", "point-sampling", "interval-linear", "interval-unscented", "ellipsoid"]
SAMPLED = ("montecarlo", "point-sampling")
# Calibration error (beyond the paper): the example uncertainties of samples/data (0.1% of the focal lengths,
# 0.5 px on the principal points, ...; see samples/data/README.md and paper_endoscope_calib_std.yml).
DATA = os.path.join(HERE, "..", "data")
CALIB_COV = {"paper-endoscope": ("--calib-cov", os.path.join(DATA, "paper_endoscope_calib_std.yml")),
             "paper-rig": ("--calib-cov", os.path.join(DATA, "paper_rig.yml"))}
MOMENT_METHODS = ("--method", "linear,unscented,montecarlo,point-sampling")


def segment_points(orientation, z, length):
    h = length / 2.0
    if orientation == "x":
        return "%g,0,%g;%g,0,%g" % (-h, z, h, z)
    return "0,0,%g;0,0,%g" % (z - h, z + h)


def measure(tool, out, calib, orientation, z, length, sigma, extra=()):
    path = os.path.join(out, "_measure.json")
    run(tool, "measure", "--calib", calib, "--kind", "length", "--points=" + segment_points(orientation, z, length),
        "--sigma-p", sigma, "--samples", SEG_SAMPLES, "--output", path, *extra)
    return json.load(open(path))


def write_rows(path, rows):
    keys = list(rows[0].keys())
    with open(path, "w") as f:
        w = csv.DictWriter(f, keys)
        w.writeheader()
        w.writerows(rows)


def flatten(j, z):
    row = {"z": z, "true_value": j["true_value"]}
    for k in METHOD_KEYS:
        m = j["methods"].get(k)
        if not m:
            continue
        key = k.replace("-", "_")
        row[key + "_status"] = m["status"]
        for f in ("mean", "sigma"):
            if f in m:
                row["%s_%s" % (key, f)] = m[f]
        row[key + "_lower"], row[key + "_upper"] = m["interval"]
        if k in SAMPLED:
            row[key + "_shortest_lower"], row[key + "_shortest_upper"] = m["shortest_interval"]
            row[key + "_stderr_lower"], row[key + "_stderr_upper"] = m["stderr_interval"]
            row[key + "_stderr_mean"] = m["stderr_mean"]
            row[key + "_stderr_sigma"] = m["stderr_sigma"]
            row[key + "_skewness"] = m["skewness"]
            row[key + "_stderr_skewness"] = m["stderr_skewness"]
        if k == "point-sampling":
            row["point_sampling_point_skewness"] = m["point_skewness"]
    return row


# The 10^6-sample Monte Carlo of every segment experiment (mc_reference.py segments, fixed seed): point sampling,
# the UT and linearization are compared with it, not with the reproduction's own 2*10^4-sample runs.
REFERENCE = os.path.join(HERE, "reference", "mc_segments_1e6.csv")
GOALS = {"mean": 0.05, "sigma": 0.03, "bound": 0.05}  # issue #13: |dE| / sigma_MC, |sigma / sigma_MC - 1|, |d bound| / width
COMPARED = (("point_sampling", "point sampling"), ("unscented", "UT"), ("linear", "linearization"))


def load_reference():
    ref = {}
    for r in read_csv(REFERENCE):
        ref[(r["system"], r["orientation"], float(r["length"]), float(r["z"]), int(r["calib_error"]))] = r
    return ref


def attach_reference(rows, ref, system, orientation, calib_error):
    """Adds the reference's figures to each row as reference_* (the row's length defaults to 1 mm)."""
    for row in rows:
        r = ref[(system, orientation, float(row.get("length", 1.0)), float(row["z"]), calib_error)]
        for k in ("mean", "sigma", "lower", "upper", "stderr_mean", "stderr_sigma", "stderr_lower", "stderr_upper",
                  "samples"):
            row["reference_" + k] = r[k]


def errors_vs_reference(row, key):
    """A method's errors against the 10^6 reference: (E - E_MC) / sigma_MC, sigma / sigma_MC - 1, and the larger
    |bound - MC bound| / MC width."""
    f = lambda k: float(row[k])
    w = f("reference_upper") - f("reference_lower")
    return ((f(key + "_mean") - f("reference_mean")) / f("reference_sigma"), f(key + "_sigma") / f("reference_sigma") - 1,
            max(abs(f(key + "_lower") - f("reference_lower")), abs(f(key + "_upper") - f("reference_upper"))) / w)


def within_goals(e):
    return abs(e[0]) <= GOALS["mean"] and abs(e[1]) <= GOALS["sigma"] and e[2] <= GOALS["bound"]


def point_sampling_rows(system, what, rows):
    """One summary row: point sampling, the UT and linearization against the 10^6 reference over an experiment's
    rows, and how many rows meet all three goals."""
    text = []
    for key, name in COMPARED:
        e = [errors_vs_reference(r, key) for r in rows]
        text.append("%s |dE| <= %.3f sigma_MC, sigma %+.1f%% .. %+.1f%%, bounds <= %.1f%% of the width, %d of %d within "
                    "the goals" % (name, max(abs(x[0]) for x in e), 100 * min(x[1] for x in e),
                                   100 * max(x[1] for x in e), 100 * max(x[2] for x in e),
                                   sum(within_goals(x) for x in e), len(e)))
    ps = max(float(r["point_sampling_point_skewness"]) for r in rows)
    se = max(float(r["reference_stderr_sigma"]) / float(r["reference_sigma"]) for r in rows)
    return (system, "(beyond the paper) point sampling vs 10^6 Monte Carlo, %s" % what,
            "; ".join(text) + " (MC s.e. of sigma <= %.2f%%; point skewness check <= %.2f)" % (100 * se, ps))


def goals_table(groups, path):
    """The README's and the methods page's table: per experiment group and method, the largest errors against the
    10^6 reference and the count within the goals; also one CSV row per experiment and method."""
    lines = ["| system | segment | calibration error | method | max \\|E − E_MC\\| / σ_MC | σ / σ_MC − 1 | "
             "max bound error (% of MC width) | within the goals |", "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    per = []
    for system, segment, calib, rows in groups:
        for key, name in COMPARED:
            e = [errors_vs_reference(r, key) for r in rows]
            lines.append("| %s | %s | %s | %s | %.3f | %+.1f%% .. %+.1f%% | %.1f | %d of %d |" %
                         (system, segment, "yes" if calib else "no", name, max(abs(x[0]) for x in e),
                          100 * min(x[1] for x in e), 100 * max(x[1] for x in e), 100 * max(x[2] for x in e),
                          sum(within_goals(x) for x in e), len(e)))
            for r, x in zip(rows, e):
                per.append({"system": system, "segment": segment, "calib_error": calib, "z": r["z"],
                            "length": r.get("length", 1.0), "method": key, "mean_error": x[0], "sigma_error": x[1],
                            "bound_error": x[2], "within_goals": int(within_goals(x))})
    with open(path + ".md", "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    write_rows(path + ".csv", per)
    return per


def segments_experiments(tool, out):
    """Fig. 8-10 on the endoscope (1 mm x- and z-segments, sigma_p = 0.3 px) and the rig's segments."""
    summary = []
    res = {}
    ref = load_reference()
    for o in ("x", "z"):
        rows, k_rows = [], []
        for z in ENDO_Z:
            j = measure(tool, out, "paper-endoscope", o, z, 1.0, 0.3)
            rows.append(flatten(j, z))
            if z in (10, 30):
                for k, suffix in (("montecarlo", ""), ("point-sampling", "_point_sampling")):
                    h = j["methods"][k]["histogram"]
                    write_rows(os.path.join(out, "fig9_%s_z%g%s.csv" % (o, z, suffix)),
                               [{"lower_edge": h["edges"][i], "upper_edge": h["edges"][i + 1], "count": h["counts"][i]}
                                for i in range(len(h["counts"]))])
            kr = {"z": z}
            for kappa in KAPPAS:
                jk = measure(tool, out, "paper-endoscope", o, z, 1.0, 0.3,
                             ("--method", "unscented,interval-unscented", "--kappa", kappa))
                u, iu = jk["methods"]["unscented"], jk["methods"]["interval-unscented"]
                kr["k%d_mean" % kappa], kr["k%d_sigma" % kappa] = u["mean"], u["sigma"]
                kr["k%d_lower" % kappa], kr["k%d_upper" % kappa] = iu["interval"]
            k_rows.append(kr)
        c_rows = [flatten(measure(tool, out, "paper-endoscope", o, z, 1.0, 0.3, MOMENT_METHODS + CALIB_COV["paper-endoscope"]), z)
                  for z in ENDO_Z]
        attach_reference(rows, ref, "endoscope", o, 0)
        attach_reference(c_rows, ref, "endoscope", o, 1)
        write_rows(os.path.join(out, "fig8_endoscope_%s.csv" % o), rows)
        write_rows(os.path.join(out, "fig10_endoscope_%s.csv" % o), k_rows)
        write_rows(os.path.join(out, "fig8_endoscope_%s_calib.csv" % o), c_rows)
        res[o] = (rows, k_rows, c_rows)

    xr, zr = res["x"][0], res["z"][0]
    f = lambda r, k: float(r[k])
    summary.append(("endoscope", "x-segment: r skewed even at small z, biased, bias growing with z",
                    "MC skewness %.2f +- %.2f (z = 10) .. %.2f (z = 40); bias %.4f mm (z = 10) .. %.4f mm (z = 40)" %
                    (f(xr[0], "montecarlo_skewness"), f(xr[0], "montecarlo_stderr_skewness"),
                     f(xr[-1], "montecarlo_skewness"), f(xr[0], "montecarlo_mean") - 1,
                     f(xr[-1], "montecarlo_mean") - 1)))
    near = [abs(f(r, "montecarlo_skewness")) for r in zr if f(r, "z") <= 25]
    far = [abs(f(r, "montecarlo_skewness")) for r in zr if f(r, "z") > 25]
    summary.append(("endoscope", "z-segment: near normal until z ~ 25 mm",
                    "MC |skewness| <= %.2f for z <= 25 mm, up to %.2f beyond" % (max(near), max(far))))
    lin = max(abs(f(r, "linear_sigma") / f(r, "montecarlo_sigma") - 1) for r in xr)
    summary.append(("endoscope", "linearization gets sigma_r wrong for the x-segment",
                    "sigma_r off by up to %.0f%% of Monte Carlo's" % (100 * lin)))
    for o, rows in (("x", xr), ("z", zr)):
        dm = max(abs(f(r, "unscented_mean") - f(r, "montecarlo_mean")) / f(r, "montecarlo_sigma") for r in rows)
        ds = [f(r, "unscented_sigma") / f(r, "montecarlo_sigma") - 1 for r in rows]
        summary.append(("endoscope", "UT gets E[r] and sigma_r right (%s-segment)" % o,
                        "|E_UT - E_MC| <= %.2f sigma_MC; sigma_UT / sigma_MC - 1 from %+.1f%% to %+.1f%%" %
                        (dm, 100 * min(ds), 100 * max(ds))))
    for o, rows in (("x", xr), ("z", zr)):
        gap = max(max(abs(f(r, "interval_linear_lower") - f(r, "interval_unscented_lower")),
                      abs(f(r, "interval_linear_upper") - f(r, "interval_unscented_upper"))) /
                  (f(r, "interval_unscented_upper") - f(r, "interval_unscented_lower")) for r in rows)
        contain = all(f(r, "interval_unscented_lower") <= f(r, "montecarlo_lower") and
                      f(r, "montecarlo_upper") <= f(r, "interval_unscented_upper") and
                      f(r, "interval_linear_lower") <= f(r, "montecarlo_lower") and
                      f(r, "montecarlo_upper") <= f(r, "interval_linear_upper") for r in rows)
        ell = all(f(r, "interval_unscented_lower") <= f(r, "ellipsoid_lower") + 1e-12 and
                  f(r, "ellipsoid_upper") <= f(r, "interval_unscented_upper") + 1e-12 for r in rows)
        summary.append(("endoscope", "UT+interval and linearization+interval nearly the same, wider than MC (%s)" % o,
                        "bounds differ by <= %.2f%% of the width; contain the MC interval at every z: %s; exact "
                        "ellipsoid range inside the interval bound: %s" % (100 * gap, "yes" if contain else "NO",
                                                                           "yes" if ell else "NO")))
    for o in ("x", "z"):
        krows = res[o][1]
        ds = max((max(f(r, "k%d_sigma" % k) for k in KAPPAS) - min(f(r, "k%d_sigma" % k) for k in KAPPAS)) /
                 f(r, "k4_sigma") for r in krows)
        # Bound changes relative to the true length (1 mm): the z-segment's lower bound reaches 0 beyond ~20 mm.
        db = max(max(abs(f(r, "k%d_%s" % (k, b)) - f(r, "k4_%s" % b)) for k in KAPPAS
                     for b in ("lower", "upper")) for r in krows) / 1.0
        summary.append(("endoscope", "kappa 0..8: sigma_r changes up to 25%%, bounds < 0.2%% (%s)" % o,
                        "sigma_r changes up to %.0f%%, interval bounds up to %.2f%% of r" % (100 * ds, 100 * db)))
    # The rig: 10 mm and 100 mm x-segments at 1, 2, 3 m, sigma_p = 1 px (not in the paper), without and with
    # calibration error.
    rig_rows, rig_calib_rows = [], []
    for length in (10, 100):
        for z in (1000, 2000, 3000):
            r = flatten(measure(tool, out, "paper-rig", "x", z, length, 1.0), z)
            r["length"] = length
            rig_rows.append(r)
            r = flatten(measure(tool, out, "paper-rig", "x", z, length, 1.0, MOMENT_METHODS + CALIB_COV["paper-rig"]), z)
            r["length"] = length
            rig_calib_rows.append(r)
    attach_reference(rig_rows, ref, "rig", "x", 0)
    attach_reference(rig_calib_rows, ref, "rig", "x", 1)
    write_rows(os.path.join(out, "rig_segments.csv"), rig_rows)
    write_rows(os.path.join(out, "rig_segments_calib.csv"), rig_calib_rows)
    for r in rig_rows:
        summary.append(("rig", "(beyond the paper) %g mm x-segment at z = %g mm" % (f(r, "length"), f(r, "z")),
                        "MC mean %.3f, sigma %.3f, skewness %.2f; sigma_lin/MC %.3f, sigma_UT/MC %.3f; "
                        "MC [%.2f, %.2f], UT+interval [%.2f, %.2f], ellipsoid [%.2f, %.2f]" %
                        (f(r, "montecarlo_mean"), f(r, "montecarlo_sigma"), f(r, "montecarlo_skewness"),
                         f(r, "linear_sigma") / f(r, "montecarlo_sigma"),
                         f(r, "unscented_sigma") / f(r, "montecarlo_sigma"), f(r, "montecarlo_lower"),
                         f(r, "montecarlo_upper"), f(r, "interval_unscented_lower"), f(r, "interval_unscented_upper"),
                         f(r, "ellipsoid_lower"), f(r, "ellipsoid_upper"))))
    groups = []
    for o in ("x", "z"):
        summary.append(point_sampling_rows("endoscope", "%s-segment, z = 10 .. 40 mm" % o, res[o][0]))
        summary.append(point_sampling_rows("endoscope", "%s-segment, with calibration error" % o, res[o][2]))
        groups += [("endoscope", "1 mm %s, z = 10–40 mm" % o, 0, res[o][0]),
                   ("endoscope", "1 mm %s, z = 10–40 mm" % o, 1, res[o][2])]
    summary.append(point_sampling_rows("rig", "10 and 100 mm x-segments, z = 1 .. 3 m", rig_rows))
    summary.append(point_sampling_rows("rig", "x-segments, with calibration error", rig_calib_rows))
    groups += [("rig", "10, 100 mm x, z = 1–3 m", 0, rig_rows), ("rig", "10, 100 mm x, z = 1–3 m", 1, rig_calib_rows)]
    per = goals_table(groups, os.path.join(out, "point_sampling_goals"))
    ps = [p for p in per if p["method"] == "point_sampling"]
    summary.append(("both", "(beyond the paper) point sampling within the goals of issue #13 against 10^6 Monte Carlo",
                    "%d of %d segment experiments (mean, sigma and both bounds)" % (sum(p["within_goals"] for p in ps),
                                                                                    len(ps))))
    os.remove(os.path.join(out, "_measure.json"))
    return summary


def print_table(title, rows):
    print("\n" + title)
    w1 = max(len(r[0]) for r in rows)
    w2 = max(len(r[1]) for r in rows)
    print("  %-*s  %-*s  %s" % (w1, "system", w2, "the paper", "ours"))
    for r in rows:
        print("  %-*s  %-*s  %s" % (w1, r[0], w2, r[1], r[2]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tool", required=True, help="path to the stereo_uncertainty executable")
    ap.add_argument("--out", default="out/reproduction", help="directory of the CSV files")
    ap.add_argument("--figures", default=None, help="directory of the PNG figures (default: OUT)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    start = time.time()
    rows = points_experiments(a.tool, a.out)
    print_table("Points (Fig. 5-7; Monte Carlo %d samples per point, %d per cell of Fig. 6)" %
                (SAMPLES["fig5"], SAMPLES["fig6"]), rows)
    seg_rows = segments_experiments(a.tool, a.out)
    print_table("Segment length (Fig. 8-10; sigma_p = 0.3 px on the endoscope, 1 px on the rig; P = 0.9545; Monte "
                "Carlo %d samples per z)" % SEG_SAMPLES, seg_rows)
    rows += seg_rows
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump([{"system": r[0], "paper": r[1], "ours": r[2]} for r in rows], f, indent=1)
    figures = a.figures or a.out
    # Debian's python3-matplotlib belongs to /usr/bin/python3, which may not be the python3 first in PATH.
    python = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
    subprocess.run([python, os.path.join(HERE, "plot_figures.py"), a.out, figures], check=True)
    print("\nCSV files in %s, figures in %s (%.0f s)" % (a.out, figures, time.time() - start))


if __name__ == "__main__":
    main()
