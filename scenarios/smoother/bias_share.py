#!/usr/bin/env python3
"""Share of each method's control-point error that is the emulator's common CLAS error.

The common CLAS error (gnss_errors.csv, clas*_common_*: the part shared by the four antennas,
correlated over minutes) is not observable from CLAS, moving base or motion. No smoother can
remove it; this prints how much of the control-point mean-square error it is, per axis:
  share = 1 - mean((e_C - b)^2) / mean(e_C^2),  e_C = estimate - truth, b = the common error
(averaged over the antennas with a valid CLAS). RMS(e_C - b) bounds what any smoother can gain:
a smoother that removed every error but the common one would be left with RMS(b). Also printed:
the mean of the four antennas' total CLAS errors, and RMS(e_C - that mean): the part of the error
that is not CLAS at all (the control-point model, e.g. the yaw-only formula under roll).

Usage: bias_share.py RUN_DIR [RUN_DIR ...]   (directories written by `adtbench run`)
"""
import csv
import math
import sys


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(dirs):
    acc = {}
    for d in dirs:
        truth = {r["t_sec"]: r for r in read(f"{d}/truth.csv")}
        errs = {r["t_sec"]: r for r in read(f"{d}/gnss_errors.csv")}
        for r in read(f"{d}/estimates.csv"):
            if r["control_point_valid"] != "1":
                continue
            t, e = truth.get(r["t_sec"]), errs.get(r["t_sec"])
            if t is None or e is None:
                continue
            b = [0.0, 0.0, 0.0]
            tot = [0.0, 0.0, 0.0]
            n = 0
            for i in range(1, 5):
                v = [float(e[f"clas{i}_common_{a}_m"]) for a in "enu"]
                w = [float(e[f"clas{i}_total_{a}_m"]) for a in "enu"]
                if all(math.isfinite(x) for x in v + w):
                    b = [p + q for p, q in zip(b, v)]
                    tot = [p + q for p, q in zip(tot, w)]
                    n += 1
            if n == 0:
                continue
            b = [x / n for x in b]
            tot = [x / n for x in tot]
            s = acc.setdefault(r["method"], [[0.0] * 5 for _ in range(3)] + [0])
            for k, a in enumerate("enu"):
                err = float(r[f"c_{a}_m"]) - float(t[f"c_{a}_m"])
                s[k][0] += err * err
                s[k][1] += b[k] * b[k]
                s[k][2] += (err - b[k]) ** 2
                s[k][3] += tot[k] * tot[k]
                s[k][4] += (err - tot[k]) ** 2
            s[3] += 1
    print("| method | axis | RMS error cm | RMS common CLAS cm | RMS error - common cm | common share of MSE "
          "| RMS 4-antenna mean CLAS error cm | RMS error - that mean cm |")
    print("|---|---|---:|---:|---:|---:|---:|---:|")
    for m, s in acc.items():
        n = s[3]
        for k, a in enumerate("ENU"):
            e2, b2, r2, t2, q2 = (x / n for x in s[k])
            print(f"| {m} | {a} | {100 * math.sqrt(e2):.2f} | {100 * math.sqrt(b2):.2f} | "
                  f"{100 * math.sqrt(r2):.2f} | {100 * (1 - r2 / e2):.1f} % | {100 * math.sqrt(t2):.2f} | "
                  f"{100 * math.sqrt(q2):.2f} |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
