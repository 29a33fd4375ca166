#!/usr/bin/env python3
"""RMS of each method's antenna position errors (E, N, U, cm), the four antennas pooled.

The control point's error mixes the estimate with the control-point formula's model error (on a
slope the yaw formula, which takes the sections level, errs by the antennas' height times the
tilt for every method alike). The antennas are what the estimator solves: this compares methods
where the formula would hide the difference. Optionally only epochs with T0 <= t < T1.

Usage: antenna_rms.py RUN_DIR [T0 T1]   (a directory written by `adtbench run`, with truth.csv
                                         and estimates.csv)
"""
import csv
import math
import sys


def read(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"antenna_rms.py: {path}: {e.strerror}")
    if not rows:
        sys.exit(f"antenna_rms.py: {path}: no data rows")
    return rows


def need(path, row, keys):
    missing = [k for k in keys if k not in row]
    if missing:
        sys.exit(f"antenna_rms.py: {path}: missing column(s) {', '.join(missing)}")


def main(args):
    if len(args) not in (1, 3):
        sys.exit(__doc__.strip())
    d = args[0]
    t0, t1 = (float(args[1]), float(args[2])) if len(args) == 3 else (-math.inf, math.inf)
    cols = [f"a{i}_{a}_m" for i in range(1, 5) for a in "enu"]
    truth_rows = read(f"{d}/truth.csv")
    need(f"{d}/truth.csv", truth_rows[0], ["t_sec"] + cols)
    truth = {r["t_sec"]: r for r in truth_rows}
    est = read(f"{d}/estimates.csv")
    need(f"{d}/estimates.csv", est[0], ["method", "t_sec"] + cols + [f"a{i}_valid" for i in range(1, 5)])
    acc = {}
    for r in est:
        t = truth.get(r["t_sec"])
        if t is None or not t0 <= float(r["t_sec"]) < t1:
            continue
        s = acc.setdefault(r["method"], [0.0, 0.0, 0.0, 0])
        for i in range(1, 5):
            if r[f"a{i}_valid"] != "1":
                continue
            for k, a in enumerate("enu"):
                s[k] += (float(r[f"a{i}_{a}_m"]) - float(t[f"a{i}_{a}_m"])) ** 2
            s[3] += 1
    print("method                      E cm    N cm    U cm  antenna epochs")
    for m, s in acc.items():
        if s[3]:
            print(f"{m:24s} {100 * math.sqrt(s[0] / s[3]):7.2f} {100 * math.sqrt(s[1] / s[3]):7.2f} "
                  f"{100 * math.sqrt(s[2] / s[3]):7.2f}  {s[3]}")


if __name__ == "__main__":
    main(sys.argv[1:])
