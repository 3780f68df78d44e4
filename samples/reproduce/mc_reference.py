#!/usr/bin/env python3
"""The 10^6-sample Monte Carlo references of point sampling's goals (issue #13), written reproducibly.

  python3 mc_reference.py segments --tool TOOL [--only N] [--output CSV]
      every segment experiment of the reproduction (reproduce.py: the endoscope's 1 mm x- and z-segments at
      z = 10 .. 40 mm, the rig's 10 and 100 mm x-segments at 1, 2, 3 m, each without and with calibration
      error; 64 rows) by a 10^6-sample Monte Carlo with the fixed seed SEED. Default output:
      samples/reproduce/reference/mc_segments_1e6.csv (committed: reproduce.py compares against it).
      --only N reruns the N-th row alone and prints it (the e2e test checks one row against the file).
  python3 mc_reference.py check --tool TOOL [--output CSV]
      the threshold of point sampling's Gaussian-points check: the endoscope's 1 mm segments at z = 40 mm and
      the rig's 10 mm segment at 3 m for growing sigma_p, point sampling (10^6 samples, so that its own
      sampling error is small against the error looked for) against a 10^6-sample Monte Carlo, beside the
      check value point_skewness. Default output: samples/reproduce/reference/point_check_1e6.csv.

Each tool run takes ~5-15 s of two cores; 'segments' ~10 min, 'check' ~5 min on an idle machine.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import reproduce  # noqa: E402  (the experiments' definitions: one place)

SAMPLES = 1000000
SEED = 20261213  # not the tools' default seed, so the reference shares no draws with the reproduction's runs
REFERENCE_DIR = os.path.join(HERE, "reference")
SEGMENTS_CSV = os.path.join(REFERENCE_DIR, "mc_segments_1e6.csv")
CHECK_CSV = os.path.join(REFERENCE_DIR, "point_check_1e6.csv")
KEYS = ("mean", "sigma", "lower", "upper", "stderr_mean", "stderr_sigma", "stderr_lower", "stderr_upper", "skewness")


def segment_experiments():
    """(system, calib, orientation, length, z, sigma_p, calib_error) of every segment experiment, in
    reproduce.py's order."""
    rows = []
    for o in ("x", "z"):
        for calib_error in (0, 1):
            for z in reproduce.ENDO_Z:
                rows.append(("endoscope", "paper-endoscope", o, 1.0, z, 0.3, calib_error))
    for calib_error in (0, 1):
        for length in (10, 100):
            for z in (1000, 2000, 3000):
                rows.append(("rig", "paper-rig", "x", length, z, 1.0, calib_error))
    return rows


def run_measure(tool, calib, o, length, z, sigma, calib_error, methods, extra=()):
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "m.json")
        args = ["measure", "--calib", calib, "--kind", "length", "--points=" + reproduce.segment_points(o, z, length),
                "--sigma-p", sigma, "--method", methods, "--output", path] + list(extra)
        if calib_error:
            args += list(reproduce.CALIB_COV[calib])
        reproduce.run(tool, *args)
        return json.load(open(path))["methods"]


def reference_row(tool, e):
    system, calib, o, length, z, sigma, calib_error = e
    m = run_measure(tool, calib, o, length, z, sigma, calib_error, "montecarlo",
                    ("--samples", SAMPLES, "--seed", SEED))["montecarlo"]
    if m["status"] != "ok":
        sys.exit("mc_reference: Monte Carlo status %s for %s" % (m["status"], e))
    row = {"system": system, "orientation": o, "length": length, "z": z, "sigma_p": sigma,
           "calib_error": calib_error, "samples": m["samples"], "seed": SEED}
    row["lower"], row["upper"] = m["interval"]
    row["stderr_lower"], row["stderr_upper"] = m["stderr_interval"]
    for k in ("mean", "sigma", "stderr_mean", "stderr_sigma", "skewness"):
        row[k] = m[k]
    return row


def write(path, rows):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w") as f:
        w = csv.DictWriter(f, list(rows[0].keys()), lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in r.items()})


def segments(a):
    exps = segment_experiments()
    if a.only is not None:
        print(json.dumps(reference_row(a.tool, exps[a.only])))
        return
    rows = []
    for i, e in enumerate(exps):
        rows.append(reference_row(a.tool, e))
        print("%d/%d %s" % (i + 1, len(exps), e), flush=True)
    write(a.output or SEGMENTS_CSV, rows)


CHECK_CASES = [("endoscope", "paper-endoscope", o, 1.0, 40, s) for o in ("x", "z")
               for s in (0.3, 0.6, 1.0, 1.25, 1.5, 1.75, 2.0)] + \
              [("rig", "paper-rig", "x", 10, 3000, s) for s in (1, 5, 10, 15)]


def check(a):
    rows = []
    for system, calib, o, length, z, sigma in CHECK_CASES:
        m = run_measure(a.tool, calib, o, length, z, sigma, 0, "montecarlo,point-sampling",
                        ("--samples", SAMPLES, "--point-samples", SAMPLES, "--seed", SEED))
        mc, ps = m["montecarlo"], m["point-sampling"]
        if mc["status"] != "ok" or ps["status"] != "ok":
            sys.exit("mc_reference: status %s / %s at %s" % (mc["status"], ps["status"], (system, o, sigma)))
        w = mc["interval"][1] - mc["interval"][0]
        row = {"system": system, "orientation": o, "length": length, "z": z, "sigma_p": sigma,
               "point_skewness": ps["point_skewness"], "mc_mean": mc["mean"], "mc_sigma": mc["sigma"],
               "mc_lower": mc["interval"][0], "mc_upper": mc["interval"][1], "mc_stderr_mean": mc["stderr_mean"],
               "ps_mean": ps["mean"], "ps_sigma": ps["sigma"], "ps_lower": ps["interval"][0],
               "ps_upper": ps["interval"][1],
               "mean_error": (ps["mean"] - mc["mean"]) / mc["sigma"],
               "sigma_error": ps["sigma"] / mc["sigma"] - 1,
               "bound_error": max(abs(ps["interval"][0] - mc["interval"][0]),
                                  abs(ps["interval"][1] - mc["interval"][1])) / w,
               "samples": SAMPLES, "seed": SEED}
        rows.append(row)
        print("%s %s sigma_p %g: check %.3f, mean %+.4f sigma, sigma %+.2f%%, bound %.2f%%" %
              (system, o, sigma, row["point_skewness"], row["mean_error"], 100 * row["sigma_error"],
               100 * row["bound_error"]), flush=True)
    write(a.output or CHECK_CSV, rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("what", choices=("segments", "check"))
    ap.add_argument("--tool", required=True)
    ap.add_argument("--output", default=None)
    ap.add_argument("--only", type=int, default=None)
    a = ap.parse_args()
    segments(a) if a.what == "segments" else check(a)


if __name__ == "__main__":
    main()
