#!/usr/bin/env python3
"""CLAS-only outage: run clas_outage.yaml, blank every clas<i> group of gnss.csv for
START <= t < END (status none, nan values: what a receiver without corrections outputs in the
bench's format), then `adtbench estimate` the cut log against the run's truth and print each
method's control-point error during the outage (max and RMS horizontal, max 3-D) and
availability.

Usage: clas_outage.py ADTBENCH OUT_DIR [--start 120] [--end 150] [--seed 1]
"""
import argparse
import csv
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("adtbench")
    ap.add_argument("out")
    ap.add_argument("--start", type=float, default=120.0)
    ap.add_argument("--end", type=float, default=150.0)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    scenario = os.path.join(HERE, "clas_outage.yaml")
    run = os.path.join(a.out, "run")
    subprocess.run([a.adtbench, "run", scenario, "--out", run, "--seed", str(a.seed)], check=True,
                   stdout=subprocess.DEVNULL)
    cut = os.path.join(a.out, "gnss_cut.csv")
    with open(os.path.join(run, "gnss.csv"), newline="") as f, open(cut, "w", newline="") as g:
        r = csv.reader(f)
        w = csv.writer(g, lineterminator="\n")
        header = next(r)
        w.writerow(header)
        clas = [k for k, h in enumerate(header) if h.startswith("clas")]
        for row in r:
            if a.start <= float(row[0]) < a.end:
                for k in clas:
                    h = header[k]
                    row[k] = "none" if h.endswith("_status") else ("-1" if h.endswith("_ns") else "nan")
            w.writerow(row)
    est = os.path.join(a.out, "estimate")
    subprocess.run([a.adtbench, "estimate", cut, "--truck", scenario, "--reference",
                    os.path.join(run, "truth.csv"), "--out", est], check=True, stdout=subprocess.DEVNULL)
    truth = {}
    with open(os.path.join(run, "truth.csv"), newline="") as f:
        for row in csv.DictReader(f):
            truth[row["t_sec"]] = row
    stats = {}
    with open(os.path.join(est, "estimates.csv"), newline="") as f:
        for row in csv.DictReader(f):
            t = float(row["t_sec"])
            if not (a.start <= t < a.end):
                continue
            s = stats.setdefault(row["method"], {"n": 0, "valid": 0, "h2": 0.0, "hmax": 0.0, "max3": 0.0})
            s["n"] += 1
            if row["control_point_valid"] != "1":
                continue
            tr = truth[row["t_sec"]]
            e = [float(row[f"c_{x}_m"]) - float(tr[f"c_{x}_m"]) for x in "enu"]
            h = math.hypot(e[0], e[1])
            s["valid"] += 1
            s["h2"] += h * h
            s["hmax"] = max(s["hmax"], h)
            s["max3"] = max(s["max3"], math.sqrt(sum(x * x for x in e)))
    print(f"CLAS outage {a.start:g}-{a.end:g} s, seed {a.seed}: control point during the outage")
    print("| method | available % | RMS horizontal m | max horizontal m | max 3-D m |")
    print("|---|---:|---:|---:|---:|")
    for m, s in stats.items():
        v = s["valid"]
        rms = math.sqrt(s["h2"] / v) if v else float("nan")
        print(f"| {m} | {100 * v / s['n']:.1f} | {rms:.3f} | {s['hmax'] if v else float('nan'):.3f} | "
              f"{s['max3'] if v else float('nan'):.3f} |")


if __name__ == "__main__":
    sys.exit(main())
