# sim/gnss: solution-level GNSS emulator (CLAS, moving-base RTK, reference RTK, faults).
# Links core only (no ODE): it takes TruthSamples and is tested on analytic trajectories.
# Fault models: one file per kind behind sim/gnss/fault_model.h.
adt_add_library(gnss
  SOURCES gauss_markov.cc fix_state_machine.cc gnss_options.cc sky_model.cc wrong_fix_geometry.cc
          fault_model.cc output_history.cc clas_wrong_fix.cc pair_wrong_fix.cc antenna_wrong_fix.cc
          antenna_slip.cc stale_base.cc clas_jump_common.cc clas_refix_bias.cc dropout.cc stuck.cc latency.cc gnss_emulator.cc
  PUBLIC_DEPS adt::core)
