# Golden bands of regression suite 'default', written by adtbench regress --update-golden.
# Review changes like code: value is the reference run's figure; a check passes when |actual - value| <= max(abs_tol, rel_tol * |value|).
figure8_seed1:
  truth.proposed.heading_deg.rms: {value: 0.09523319830441543, rel_tol: 0.15, abs_tol: 0}
  truth.proposed.articulation_deg.rms: {value: 0.11514159842468827, rel_tol: 0.15, abs_tol: 0}
  truth.proposed.east_m.rms: {value: 0.03313788661676861, rel_tol: 0.3, abs_tol: 0}
  truth.proposed.north_m.rms: {value: 0.04199930236617982, rel_tol: 0.3, abs_tol: 0}
  truth.proposed.up_m.rms: {value: 0.09368480258898257, rel_tol: 0.3, abs_tol: 0}
  truth.clas_only.heading_deg.rms: {value: 0.8791576091294758, rel_tol: 0.25, abs_tol: 0}
  ref.proposed.heading_deg.rms: {value: 0.007572051698684036, rel_tol: 0.25, abs_tol: 0}
figure8_seed2:
  truth.proposed.heading_deg.rms: {value: 0.09480775014212812, rel_tol: 0.15, abs_tol: 0}
  truth.proposed.articulation_deg.rms: {value: 0.11781371913379084, rel_tol: 0.15, abs_tol: 0}
  truth.proposed.east_m.rms: {value: 0.04359261454337942, rel_tol: 0.3, abs_tol: 0}
  truth.proposed.north_m.rms: {value: 0.030635797751107346, rel_tol: 0.3, abs_tol: 0}
  truth.proposed.up_m.rms: {value: 0.04175327428580679, rel_tol: 0.3, abs_tol: 0}
  truth.clas_only.heading_deg.rms: {value: 0.8647145594337029, rel_tol: 0.25, abs_tol: 0}
  ref.proposed.heading_deg.rms: {value: 0.0075526575216378075, rel_tol: 0.25, abs_tol: 0}
figure8_seed3:
  truth.proposed.heading_deg.rms: {value: 0.10048077400759013, rel_tol: 0.15, abs_tol: 0}
  truth.proposed.articulation_deg.rms: {value: 0.12718164948326172, rel_tol: 0.15, abs_tol: 0}
  truth.proposed.east_m.rms: {value: 0.0442973784138844, rel_tol: 0.3, abs_tol: 0}
  truth.proposed.north_m.rms: {value: 0.03300248286717513, rel_tol: 0.3, abs_tol: 0}
  truth.proposed.up_m.rms: {value: 0.05807410479722643, rel_tol: 0.3, abs_tol: 0}
  truth.clas_only.heading_deg.rms: {value: 0.9932999559063947, rel_tol: 0.25, abs_tol: 0}
  ref.proposed.heading_deg.rms: {value: 0.007325437263372098, rel_tol: 0.25, abs_tol: 0}
static:
  truth.proposed.heading_deg.std: {value: 0.09420813446480626, rel_tol: 0.15, abs_tol: 0}
  truth.proposed.articulation_deg.std: {value: 0.11653794501505696, rel_tol: 0.15, abs_tol: 0}
  truth.proposed.east_m.std: {value: 0.01144812271197667, rel_tol: 0.3, abs_tol: 0}
  truth.clas_only.heading_deg.std: {value: 0.08479875729041549, rel_tol: 0.25, abs_tol: 0}
bridge:
  truth.proposed.heading_deg.availability_pct: {value: 87.85202466255625, rel_tol: 0.05, abs_tol: 0}
  truth.proposed.heading_deg.rms: {value: 2.1726314095404606, rel_tol: 0.3, abs_tol: 0}
wrong_fix_pair_1_3:
  faults.proposed.pair_1-3.heading_deg.max: {value: 0.646496799949066, rel_tol: 0.3, abs_tol: 0}
  faults.proposed_robust.pair_1-3.heading_deg.max: {value: 0.3187102398143002, rel_tol: 0.3, abs_tol: 0}
wrong_fix_clas_3:
  faults.proposed.horizontal_m.max: {value: 0.12739930556969564, rel_tol: 0.3, abs_tol: 0}
