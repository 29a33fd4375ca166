#!/usr/bin/env python3
"""Time correlation of the moving-base baseline errors of runs: the smoothers' calibration.

The smoothers treat each epoch's baselines as independent and inflate the angle variances they
report by what the errors' correlation in time adds to an average (estimator/smoother.h,
CorrelatedAverageInflation). That needs two numbers per receiver and site, the keys
estimator.smoother.moving_base_correlated_fraction (c) and moving_base_tau_sec (tau): the error
autocorrelation at lag L > 0 is modelled as c exp(-L / tau) (a Gauss-Markov part of share c, the
rest white). This fits them to the errors the emulator injected (gnss_errors.csv, mb*_total_*: the
baseline less the truth, horizontal axes), over fixed epochs that are not wrong fixes, pooled over
the pairs and E/N: the autocorrelation at each lag is the mean of the products over the variance,
then log(rho) = log(c) - L / tau by least squares over the lags where rho > 0.05.

The runs' truth serves the calibration only, as the emulator's calibration serves the defaults;
the estimator never reads it.

Usage: mb_correlation.py RUN_DIR [RUN_DIR ...]   (directories written by `adtbench run`)

A missing or unreadable file (a directory included), an empty file, a missing column, a row with
too few or too many cells, a non-numeric cell or the two files' times disagreeing stops it with
the file, line and column named; extra columns are ignored.
"""
import csv
import math
import sys

PAIRS = ["12", "13", "14", "23", "24", "34"]
LAGS_SEC = [0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0]


def fail(msg):
    sys.exit(f"mb_correlation.py: {msg}")


def read(path, columns):
    """The rows of a CSV with every one of `columns`; a short row or a missing column is an error."""
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = [c for c in columns if c not in (reader.fieldnames or [])]
            if missing:
                fail(f"{path}: no column {missing[0]}" + ("" if reader.fieldnames else " (empty file)"))
            rows = []
            for row in reader:
                if None in row.values() or None in row:
                    cells = sum(v is not None for k, v in row.items() if k is not None) + len(row.get(None) or [])
                    fail(f"{path}:{reader.line_num}: the row has {cells} cells, the header {len(reader.fieldnames)}")
                rows.append(row)
            return rows
    except OSError as e:
        fail(f"{path}: {e.strerror}")


def number(path, line, row, column):
    try:
        return float(row[column])
    except ValueError:
        fail(f"{path}:{line}: {column}: not a number: {row[column]!r}")


def series(run_dir):
    """Per (pair, axis): {epoch index: error} over fixed, not wrong epochs; and the epoch interval."""
    status_path, errors_path = f"{run_dir}/gnss.csv", f"{run_dir}/gnss_errors.csv"
    status = read(status_path, ["t_sec"] + [f"mb{p}_status" for p in PAIRS])
    errors = read(errors_path, ["t_sec"] + [f"mb{p}_{c}" for p in PAIRS for c in ("total_e_m", "total_n_m", "wrong_fix")])
    if len(status) != len(errors):
        fail(f"{run_dir}: gnss.csv has {len(status)} rows, gnss_errors.csv {len(errors)}")
    if len(errors) < 2:
        fail(f"{errors_path}: fewer than two epochs")
    # Line k + 2 of each file: the header is line 1.
    times = [number(errors_path, k + 2, r, "t_sec") for k, r in enumerate(errors)]
    for k, r in enumerate(status):
        if number(status_path, k + 2, r, "t_sec") != times[k]:
            fail(f"{status_path}:{k + 2}: t_sec {r['t_sec']} where gnss_errors.csv has {errors[k]['t_sec']}")
    dt = (times[-1] - times[0]) / (len(times) - 1)
    if not dt > 0.0:
        fail(f"{errors_path}: t_sec does not increase")
    out = {}
    for pair in PAIRS:
        for axis in "en":
            s = {}
            for k, (st, er) in enumerate(zip(status, errors)):
                if st[f"mb{pair}_status"] != "fix" or er[f"mb{pair}_wrong_fix"] not in ("0", "false"):
                    continue
                v = number(errors_path, k + 2, er, f"mb{pair}_total_{axis}_m")
                if math.isfinite(v):
                    s[round((times[k] - times[0]) / dt)] = v
            out[(pair, axis)] = s
    return out, dt


def main(dirs):
    products = {lag: [0.0, 0] for lag in LAGS_SEC}
    variance = [0.0, 0]
    intervals = set()
    for d in dirs:
        per, dt = series(d)
        intervals.add(round(dt, 6))
        for s in per.values():
            if len(s) < 100:
                continue
            mean = sum(s.values()) / len(s)
            for v in s.values():
                variance[0] += (v - mean) ** 2
                variance[1] += 1
            for lag in LAGS_SEC:
                step = round(lag / dt)
                if step < 1:
                    continue
                for k, v in s.items():
                    w = s.get(k + step)
                    if w is not None:
                        products[lag][0] += (v - mean) * (w - mean)
                        products[lag][1] += 1
    if variance[1] == 0:
        fail("no series of 100 or more fixed epochs")
    var = variance[0] / variance[1]
    print(f"runs {len(dirs)}, epoch interval {sorted(intervals)} s, fixed samples {variance[1]}, sd {1000 * math.sqrt(var):.2f} mm")
    points = []
    print("lag_s  rho   pairs_of_samples")
    for lag in LAGS_SEC:
        total, n = products[lag]
        if n == 0:
            continue
        rho = total / n / var
        print(f"{lag:5.1f}  {rho:5.3f} {n}")
        if rho > 0.05:
            points.append((lag, math.log(rho)))
    if len(points) < 2:
        fail("fewer than two lags with rho > 0.05: no fit")
    mx = sum(p[0] for p in points) / len(points)
    my = sum(p[1] for p in points) / len(points)
    slope = sum((p[0] - mx) * (p[1] - my) for p in points) / sum((p[0] - mx) ** 2 for p in points)
    c = math.exp(my - slope * mx)
    tau = -1.0 / slope if slope < 0 else float("inf")
    print(f"moving_base_correlated_fraction {min(c, 1.0):.3f}  moving_base_tau_sec {tau:.1f}")


if __name__ == "__main__":
    if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        sys.exit(0 if len(sys.argv) >= 2 else 2)
    main(sys.argv[1:])
