#!/usr/bin/env bash
# Import + estimate of a 10-minute, 20 Hz, 10-file receiver log (4 CLAS llh .pos, 6 moving-base
# enu .pos, RTKLIB format), timed. Target: <= 5 s for both together.
#   benchmarks/import_benchmark.sh [build-dir]      (default: build)
set -euo pipefail
build=${1:-build}
adtbench=$(realpath "$build/apps/adtbench")
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
python3 - "$dir" <<'PY'
import math, sys
d = sys.argv[1]
rate, secs = 20, 600
lat0, lon0, h0 = 35.0, 137.0, 50.0
M, N = 6357626.0, 6385172.0  # WGS84 meridian / prime-vertical radii at 35 deg
layout = [(0.6, 0, 2.5), (3.4, 0, 2.5), (-5.6, 0, 2.3), (-1.4, 0, 2.3)]
pairs = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]
head_llh = "%  GPST          latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)   sdu(m)  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio\n"
head_enu = "%  GPST          e-baseline(m)  n-baseline(m)  u-baseline(m)   Q  ns   sde(m)   sdn(m)   sdu(m)  sden(m)  sdnu(m)  sdue(m) age(s)  ratio\n"
clas = [open(f"{d}/clas{i+1}.pos", "w") for i in range(4)]
mb = [open(f"{d}/mb{a+1}{b+1}.pos", "w") for a, b in pairs]
for f in clas: f.write("% program   : benchmark\n" + head_llh)
for f in mb: f.write("% program   : benchmark\n" + head_enu)
for k in range(secs * rate + 1):
    t = k / rate
    tow = 475200.0 + t
    psi = 0.05 * t  # driving on a 40 m circle at 2 m/s
    je, jn = 40 * math.cos(psi - math.pi / 2), 40 * math.sin(psi - math.pi / 2)
    p = [(je + x * math.cos(psi) - y * math.sin(psi), jn + x * math.sin(psi) + y * math.cos(psi), z) for x, y, z in layout]
    for i, f in enumerate(clas):
        e, n, u = p[i]
        f.write("2300 %10.3f %14.9f %14.9f %10.4f %3d %3d %8.4f %8.4f %8.4f %8.4f %8.4f %8.4f %6.2f %6.1f\n" % (
            tow, lat0 + math.degrees(n / M), lon0 + math.degrees(e / (N * math.cos(math.radians(lat0)))), h0 + u, 1, 18,
            0.02, 0.02, 0.04, 0.0, 0.0, 0.0, 1.0, 0.0))
    for m, (a, b) in enumerate(pairs):
        mb[m].write("2300 %10.3f %14.4f %14.4f %14.4f %3d %3d %8.4f %8.4f %8.4f %8.4f %8.4f %8.4f %6.2f %6.1f\n" % (
            tow, p[b][0] - p[a][0], p[b][1] - p[a][1], p[b][2] - p[a][2], 1, 16, 0.004, 0.004, 0.01, 0.0, 0.0, 0.0, 0.0, 20.0))
for f in clas + mb: f.close()
PY
cd "$dir"
args=()
for i in 1 2 3 4; do args+=(--clas "$i=clas$i.pos"); done
for p in 12 13 14 23 24 34; do args+=(--mb "$p=mb$p.pos"); done
# CPU time (user + sys) is what the target is judged on: the machine is shared, wall time is not
# this program's alone.
/usr/bin/time -o import.time -f "%e %U %S" "$adtbench" import "${args[@]}" --out gnss.csv -q
/usr/bin/time -o estimate.time -f "%e %U %S" "$adtbench" estimate gnss.csv --out est > /dev/null
python3 - import.time estimate.time <<'PY'
import sys
(iw, iu, isy), (ew, eu, esy) = [map(float, open(f).read().split()[-3:]) for f in sys.argv[1:]]
icpu, ecpu = iu + isy, eu + esy
print(f"import:   {iw:.2f} s wall, {icpu:.2f} s CPU ({iu:.2f} user + {isy:.2f} sys)")
print(f"estimate: {ew:.2f} s wall, {ecpu:.2f} s CPU ({eu:.2f} user + {esy:.2f} sys)")
print(f"total for 10 files x 12001 epochs: {iw + ew:.2f} s wall, {icpu + ecpu:.2f} s CPU; "
      f"CPU / 5 s target = {(icpu + ecpu) / 5.0:.2f} (wall / 5 s = {(iw + ew) / 5.0:.2f})")
PY
