#!/usr/bin/env python3
# Acceptance of proposed_robust over robustness scenarios (docs/ROBUSTNESS.md): runs each scenario
# (optionally at several seeds) and prints one Markdown row per run from its faults.json,
# metrics.json and estimates.csv: worst heading/articulation error over fault epochs for
# clas_only/proposed/proposed_robust, whole-run RMS, epochs invalid where clas_only is valid,
# correct fixes excluded / flagged on clean epochs, and the verdict
#   worst over fault epochs <= max(1 deg, clas_only's), RMS <= clas_only's, no such invalid epoch.
# Usage: [SEEDS=1,2,3] [RERUN=1] python3 scenarios/robustness/acceptance.py build/apps/adtbench OUT_DIR SCENARIO.yaml...
# (existing run directories under OUT_DIR are reused unless RERUN is set).
# Comparisons allow TIE_DEG: where proposed_robust falls back to the CLAS-only answer, its angle is
# clas_only's computed along another path, equal to within rounding (seen: 1 ulp above it).
import csv, json, math, os, subprocess, sys
TIE_DEG = 1e-9
bench = sys.argv[1]; outroot = sys.argv[2]; scen = sys.argv[3:]
seeds = [int(s) for s in os.environ.get('SEEDS', '').split(',') if s]
rows = []
for path in scen:
    name = os.path.basename(path)[:-5]
    for seed in (seeds or [None]):
        out = os.path.join(outroot, name + ('' if seed is None else '_s%d' % seed))
        cmd = [bench, 'run', path, '--out', out, '--no-report', '--no-plots', '-q', '--force', '-j', '1']
        if seed is not None: cmd += ['--seed', str(seed)]
        if not os.path.exists(os.path.join(out, 'faults.json')) or os.environ.get('RERUN'):
            subprocess.run(cmd, check=True)
        f = json.load(open(os.path.join(out, 'faults.json')))
        m = {e['method']: e for e in json.load(open(os.path.join(out, 'metrics.json')))['vs_truth']}
        valid = {}
        for r in csv.DictReader(open(os.path.join(out, 'estimates.csv'))):
            valid.setdefault(r['method'], []).append((r['heading_valid'] == '1', r['articulation_valid'] == '1'))
        for meth in ('clas_only', 'proposed', 'proposed_robust'):
            if meth not in valid:
                sys.exit('%s: method %s is not in estimator.methods (the acceptance compares clas_only, proposed and '
                         'proposed_robust)' % (path, meth))
        inv = sum(1 for c, p in zip(valid['clas_only'], valid['proposed_robust']) if (c[0] and not p[0]) or (c[1] and not p[1]))
        g = lambda meth, q, s: f.get('faults.%s.%s_deg.%s' % (meth, q, s), float('nan'))
        r = dict(scenario=name + ('' if seed is None else ' s%d' % seed), spans=f.get('faults.spans', 0))
        for q in ('heading', 'articulation'):
            co, pr, pp = g('clas_only', q, 'max'), g('proposed_robust', q, 'max'), g('proposed', q, 'max')
            r[q + '_fault_max'] = (co, pp, pr)
            r[q + '_ok'] = (not math.isfinite(pr) and not math.isfinite(co)) or (pr <= max(1.0, co) + TIE_DEG if math.isfinite(pr) else False) if f.get('faults.spans', 0) else True
            rc, rp, rr = m['clas_only'][q + '_deg']['rms'], m['proposed'][q + '_deg']['rms'], m['proposed_robust'][q + '_deg']['rms']
            r[q + '_rms'] = (rc, rp, rr)
            r[q + '_rms_ok'] = rc is None or (rr is not None and rr <= rc + TIE_DEG)
        r['invalid'] = inv
        r['excluded'] = f.get('faults.proposed_robust.clean.false_reject_pct', float('nan'))
        r['flag'] = f.get('faults.proposed_robust.clean.false_flag_pct', float('nan'))
        r['ok'] = r['heading_ok'] and r['articulation_ok'] and r['heading_rms_ok'] and r['articulation_rms_ok'] and inv == 0
        rows.append(r)
fmt = lambda t: '/'.join(('%.3g' % v) if v is not None else '-' for v in t)
print('| scenario | fault-epoch max heading ° (clas_only/proposed/robust) | max articulation ° | RMS heading ° (clas_only/proposed/robust) | RMS articulation ° | invalid where clas_only valid | clean excluded % | clean flagged % | pass |')
print('|---|---|---|---|---|---|---|---|---|')
for r in rows:
    print('| %s | %s | %s | %s | %s | %d | %.3g | %.3g | %s |' % (r['scenario'], fmt(r['heading_fault_max']), fmt(r['articulation_fault_max']), fmt(r['heading_rms']), fmt(r['articulation_rms']), r['invalid'], r['excluded'], r['flag'], 'yes' if r['ok'] else 'NO'))
print('passed %d of %d' % (sum(r['ok'] for r in rows), len(rows)))
