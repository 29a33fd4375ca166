#!/usr/bin/env python3
"""RMS of each method's antenna position errors (E, N, U, cm), the four antennas pooled.

The control point's error mixes the estimate with the control-point formula's model error (on a
slope the yaw formula, which takes the sections level, errs by the antennas' height times the
tilt for every method alike). The antennas are what the estimator solves: this compares methods
where the formula would hide the difference. Optionally only epochs with T0 <= t < T1.

Input: a RUN_DIR that is not a directory, a missing or empty truth.csv / estimates.csv, a missing
column, a short (truncated) or non-numeric row, or no estimate at a truth time is an error naming
the file (and line and column); extra columns are ignored, and estimates at times truth.csv lacks
are skipped and counted.

Usage: antenna_rms.py RUN_DIR [T0 T1]   (a directory written by `adtbench run`, with truth.csv
                                         and estimates.csv)
"""
import csv
import math
import os
import sys

AXES = "enu"


def fail(msg):
    sys.exit(f"antenna_rms.py: {msg}")


def read(path, needed):
    """The rows of a CSV file as dicts, after checking its header holds `needed`."""
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = [k for k in needed if k not in (reader.fieldnames or [])]
            if reader.fieldnames is None:
                fail(f"{path}: empty file")
            if missing:
                fail(f"{path}: missing column(s) {', '.join(missing)}")
            rows = []
            for row in reader:
                if None in row or None in row.values():
                    fail(f"{path}:{reader.line_num}: the row's field count differs from the header's "
                         f"{len(reader.fieldnames)} (truncated, or extra fields)")
                rows.append((reader.line_num, row))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    if not rows:
        fail(f"{path}: no data rows")
    return rows


def number(path, line, row, key):
    try:
        return float(row[key])
    except ValueError:
        fail(f"{path}:{line}: column {key}: not a number: {row[key]!r}")


def main(args):
    if len(args) not in (1, 3):
        fail(__doc__.strip())
    d = args[0]
    if not os.path.isdir(d):
        fail(f"{d}: not a directory (a run directory written by `adtbench run`)")
    try:
        t0, t1 = (float(args[1]), float(args[2])) if len(args) == 3 else (-math.inf, math.inf)
    except ValueError:
        fail(f"T0 and T1 must be numbers, got {args[1]!r} {args[2]!r}")
    cols = [f"a{i}_{a}_m" for i in range(1, 5) for a in AXES]
    truth_path, est_path = os.path.join(d, "truth.csv"), os.path.join(d, "estimates.csv")
    truth = {}
    for line, r in read(truth_path, ["t_sec"] + cols):
        truth[r["t_sec"]] = [number(truth_path, line, r, k) for k in cols]
    valid = [f"a{i}_valid" for i in range(1, 5)]
    acc, skipped = {}, 0
    for line, r in read(est_path, ["method", "t_sec"] + cols + valid):
        t = truth.get(r["t_sec"])
        if t is None:
            skipped += 1
            continue
        if not t0 <= number(est_path, line, r, "t_sec") < t1:
            continue
        s = acc.setdefault(r["method"], [0.0, 0.0, 0.0, 0])
        for i in range(4):
            if r[valid[i]] != "1":
                continue
            for k in range(3):
                s[k] += (number(est_path, line, r, cols[3 * i + k]) - t[3 * i + k]) ** 2
            s[3] += 1
    if not any(s[3] for s in acc.values()):
        fail(f"{est_path}: no valid antenna estimate at a time of {truth_path}"
             + (f" within [{t0}, {t1})" if len(args) == 3 else ""))
    print("method                      E cm    N cm    U cm  antenna epochs")
    for m, s in acc.items():
        if s[3]:
            print(f"{m:24s} {100 * math.sqrt(s[0] / s[3]):7.2f} {100 * math.sqrt(s[1] / s[3]):7.2f} "
                  f"{100 * math.sqrt(s[2] / s[3]):7.2f}  {s[3]}")
    if skipped:
        print(f"({skipped} estimate rows at times truth.csv does not have, skipped)")


if __name__ == "__main__":
    main(sys.argv[1:])
