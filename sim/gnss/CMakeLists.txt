# sim/gnss: solution-level GNSS emulator (CLAS, moving-base RTK, reference RTK, faults).
# Links core only (no ODE): it takes TruthSamples and is tested on analytic trajectories.
adt_add_library(gnss
  SOURCES gauss_markov.cc fix_state_machine.cc gnss_options.cc gnss_emulator.cc
  PUBLIC_DEPS adt::core)
