# The default regression suite (CI runs both tiers; see scenarios/regress/README.md).
# Statistical tier: every `golden:` band is tested over `seeds` seeds (seed, seed+1, ...) against the
# golden's per-seed values by a one-sided paired t test with a margin (rel_tol), Bonferroni over the
# suite's bands so the whole suite false-alarms with probability <= alpha. Hard bounds hold on every
# seed; ablations rerun the reference seed with a change that must move the metric.
# Exact tier: the hashes of every output of the reference seed.
# Regenerate after a deliberate change (shows the differences, then writes):
#   build/apps/adtbench regress scenarios/regress/default.yaml --update-golden --yes -j2
name: default
golden: ../../results/golden/default.yaml
seeds: 16
alpha: 0.01
detect: 0.10
cases:
  # The paper's kinematic test: accuracy, covariance consistency (NEES sentinels) and the paper's procedure.
  - name: figure8
    scenario: ../figure8.yaml
    set: {seed: 1}
    checks:
      - {metric: truth.proposed.heading_deg.rms, golden: {rel_tol: 0.03}}
      - {metric: truth.proposed.articulation_deg.rms, golden: {rel_tol: 0.03}}
      - {metric: truth.proposed.east_m.rms, golden: {rel_tol: 0.03}}
      - {metric: truth.proposed.north_m.rms, golden: {rel_tol: 0.03}}
      - {metric: truth.proposed.up_m.rms, golden: {rel_tol: 0.03}}
      - {metric: truth.proposed.heading_deg.p95, golden: {rel_tol: 0.03}}
      - {metric: truth.clas_only.heading_deg.rms, golden: {rel_tol: 0.03}}
      - {metric: ref.proposed.heading_deg.rms, golden: {rel_tol: 0.03}}
      - {metric: truth.proposed.heading_nees.mean, golden: {rel_tol: 0.05}, worse: both}
      - {metric: truth.proposed.articulation_nees.mean, golden: {rel_tol: 0.05}, worse: both}
      - {metric: truth.proposed.control_point_nees.mean, golden: {rel_tol: 0.05}, worse: both}
      - {metric: truth.proposed.heading_deg.rms, max: 0.15}
      - {metric: truth.proposed.heading_deg.availability_pct, min: 99}
      - {metric: truth.proposed.heading_nees.mean, max: 6, what: "heading covariance not overconfident (NEES, 1 dof)"}
      - {metric: truth.proposed.articulation_nees.mean, max: 6, what: "articulation covariance not overconfident (NEES, 1 dof)"}
    expect:
      - {metric: ref.proposed.heading_deg.rms, max: 0.05, what: "paper's procedure: proposed heading RMS vs RTK <= 0.05 deg"}
      - {metric: truth.proposed.control_point_nees.mean, max: 30, what: "control-point covariance not wildly overconfident"}
  - name: static
    scenario: ../static.yaml
    checks:
      - {metric: truth.proposed.heading_deg.std, golden: {rel_tol: 0.03}}
      - {metric: truth.proposed.articulation_deg.std, golden: {rel_tol: 0.03}}
      - {metric: truth.proposed.east_m.std, golden: {rel_tol: 0.03}}
      - {metric: truth.clas_only.heading_deg.std, golden: {rel_tol: 0.03}}
      - {metric: truth.proposed.heading_deg.availability_pct, min: 99}
  # Availability under loss and the re-fix times: CLAS and moving-base fix percentages after the
  # bridge move with the re-fix time (13 s CLAS, 5 s moving base by default).
  - name: bridge
    scenario: ../figure8.yaml
    set:
      duration_sec: 300
      gnss.faults.outages: [{center_e_m: 0, center_n_m: 0, radius_m: 6}]
    checks:
      - {metric: truth.proposed.heading_deg.availability_pct, golden: {rel_tol: 0, abs_tol: 0.5}}
      - {metric: inputs.clas_all.fix_pct, golden: {rel_tol: 0, abs_tol: 0.5}, what: "CLAS re-fix time after the bridge"}
      - {metric: inputs.moving_base_all.fix_pct, golden: {rel_tol: 0, abs_tol: 0.5}, what: "moving-base re-fix time after the bridge"}
      - {metric: truth.proposed.heading_deg.rms, golden: {rel_tol: 0.05}}
    expect:
      - {metric: truth.proposed.heading_deg.availability_pct, max: 99, what: "passing under the bridge interrupts the estimates"}
      - {metric: truth.proposed.heading_deg.availability_pct, min: 50, what: "the estimates come back after the bridge"}
  # Availability while the moving base is lost; the CLAS-only fallback's accuracy.
  - name: mb_loss
    scenario: ../robustness/mb_loss.yaml
    checks:
      - {metric: truth.proposed.heading_deg.availability_pct, golden: {rel_tol: 0, abs_tol: 0.5}}
      - {metric: truth.proposed.heading_deg.rms, golden: {rel_tol: 0.05}}
    expect:
      - {metric: truth.proposed.heading_deg.availability_pct, min: 90, what: "heading stays available through the moving-base loss"}
  # A wrong moving-base fix: undefended it hurts; the robust method detects and excludes it.
  # proposed_robust is the fault-hypothesis search: turning it off must lose the detection.
  - name: wrong_fix_pair_1_3
    scenario: ../robustness/wrong_fix_pair_13.yaml
    checks:
      - {metric: faults.proposed.pair_1-3.heading_deg.max, golden: {rel_tol: 0.05}}
      - {metric: faults.proposed_robust.pair_1-3.heading_deg.max, golden: {rel_tol: 0.05}}
      - metric: faults.proposed_robust.pair_1-3.detected_pct
        ablation:
          set:
            "estimator.methods[proposed_robust].fault_search": false
        min_change: 50
        what: "the fault-hypothesis search is what detects it"
    expect:
      - {metric: faults.proposed.pair_1-3.heading_deg.max, min: 0.3, of: mean, what: "an undefended wrong baseline fix visibly hurts the proposed heading"}
      - {metric: faults.proposed_robust.pair_1-3.detected_pct, min: 100, what: "the wrong fix on pair 1-3 is detected"}
      - {metric: faults.proposed_robust.pair_1-3.time_to_detection_sec, max: 0.05, what: "within one epoch"}
      - {metric: faults.proposed_robust.excluded_pct, min: 99, what: "and excluded while it lasts"}
  # A wrong CLAS fix: the paper's Huber kernel is the defence responsible (turning it off must change it).
  - name: wrong_fix_clas_3
    scenario: ../robustness/wrong_fix_clas_3_x4.yaml
    checks:
      - {metric: faults.proposed.horizontal_m.max, golden: {rel_tol: 0.05}}
      - {metric: faults.proposed.detected_pct, ablation: {set: {"estimator.methods[proposed].clas_loss": none}},
         min_change: 50, what: "Huber on CLAS is what detects it"}
    expect:
      - {metric: faults.proposed.detected_pct, min: 100, what: "Huber down-weights a 4-cycle wrong CLAS fix"}
  # Clean data: the defences' false-alarm rate and accuracy cost.
  - name: clean
    scenario: ../robustness/clean.yaml
    checks:
      - {metric: faults.proposed_robust.clean.heading_deg.rms, golden: {rel_tol: 0.03}}
      # Flags include Huber down-weighting of correct CLAS (held by its golden band); exclusions of
      # correct factors are bounded below.
      - {metric: faults.proposed_robust.clean.false_flag_pct, golden: {rel_tol: 0.25}}
      - {metric: faults.proposed_robust.clean.false_reject_pct, max: 0.1}
