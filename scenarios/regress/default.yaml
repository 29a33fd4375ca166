# The default regression suite (CI runs it): the figure-8 at three seeds, the static test, a drive
# under a bridge, and a wrong moving-base fix. Golden bands live in results/golden/default.yaml
# (rewrite with --update-golden and review the diff like code). Bounds and expected outcomes are
# stated here so they survive a golden update.
name: default
golden: ../../results/golden/default.yaml
cases:
  - name: figure8_seed1
    scenario: ../figure8.yaml
    set: {seed: 1}
    checks: &figure8_checks
      - {metric: truth.proposed.heading_deg.rms, golden: {rel_tol: 0.15}}
      - {metric: truth.proposed.articulation_deg.rms, golden: {rel_tol: 0.15}}
      - {metric: truth.proposed.east_m.rms, golden: {rel_tol: 0.3}}
      - {metric: truth.proposed.north_m.rms, golden: {rel_tol: 0.3}}
      - {metric: truth.proposed.up_m.rms, golden: {rel_tol: 0.3}}
      - {metric: truth.clas_only.heading_deg.rms, golden: {rel_tol: 0.25}}
      - {metric: ref.proposed.heading_deg.rms, golden: {rel_tol: 0.25}}
      - {metric: truth.proposed.heading_deg.rms, max: 0.15}
      - {metric: truth.proposed.heading_deg.availability_pct, min: 99}
    expect: &figure8_expect
      - {metric: ref.proposed.heading_deg.rms, max: 0.05, what: "paper's procedure: proposed heading RMS vs RTK <= 0.05 deg"}
      - {metric: truth.proposed.control_point_nees.mean, max: 30, what: "control-point covariance not wildly overconfident"}
  - name: figure8_seed2
    scenario: ../figure8.yaml
    set: {seed: 2}
    checks: *figure8_checks
    expect: *figure8_expect
  - name: figure8_seed3
    scenario: ../figure8.yaml
    set: {seed: 3}
    checks: *figure8_checks
    expect: *figure8_expect
  - name: static
    scenario: ../static.yaml
    checks:
      - {metric: truth.proposed.heading_deg.std, golden: {rel_tol: 0.15}}
      - {metric: truth.proposed.articulation_deg.std, golden: {rel_tol: 0.15}}
      - {metric: truth.proposed.east_m.std, golden: {rel_tol: 0.3}}
      - {metric: truth.clas_only.heading_deg.std, golden: {rel_tol: 0.25}}
      - {metric: truth.proposed.heading_deg.availability_pct, min: 99}
  - name: bridge
    scenario: ../figure8.yaml
    set:
      duration_sec: 300
      gnss.faults.outages: [{center_e_m: 0, center_n_m: 0, radius_m: 6}]
    checks:
      - {metric: truth.proposed.heading_deg.availability_pct, golden: {rel_tol: 0.05}}
      - {metric: truth.proposed.heading_deg.rms, golden: {rel_tol: 0.3}}
    expect:
      - {metric: truth.proposed.heading_deg.availability_pct, max: 99, what: "passing under the bridge interrupts the estimates"}
      - {metric: truth.proposed.heading_deg.availability_pct, min: 50, what: "the estimates come back after the bridge"}
  - name: wrong_fix_pair_1_3
    scenario: ../robustness/wrong_fix_pair_13.yaml
    checks:
      - {metric: faults.proposed.pair_1-3.heading_deg.max, golden: {rel_tol: 0.3}}
      - {metric: faults.proposed_robust.pair_1-3.heading_deg.max, golden: {rel_tol: 0.3}}
    expect:
      - {metric: faults.proposed.pair_1-3.heading_deg.max, min: 0.3, what: "an undefended wrong baseline fix visibly hurts the proposed heading"}
      - {metric: faults.proposed_robust.pair_1-3.detected_pct, min: 100, what: "the wrong fix on pair 1-3 is detected"}
      - {metric: faults.proposed_robust.pair_1-3.time_to_detection_sec, max: 0.05, what: "within one epoch"}
      - {metric: faults.proposed_robust.excluded_pct, min: 99, what: "and excluded while it lasts"}
  - name: wrong_fix_clas_3
    scenario: ../robustness/wrong_fix_clas_3_x4.yaml
    checks:
      - {metric: faults.proposed.horizontal_m.max, golden: {rel_tol: 0.3}}
    expect:
      - {metric: faults.proposed.detected_pct, min: 100, what: "Huber down-weights a 4-cycle wrong CLAS fix"}
