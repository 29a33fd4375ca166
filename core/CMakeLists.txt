# core: types that cross module boundaries, field reflection, named RNG streams, statistics, CSV.
# Depends on nothing of ours.
adt_add_library(core
  SOURCES antenna_layout.cc csv.cc fields.cc rng.cc stats.cc truck_state.cc types.cc
  PUBLIC_DEPS Eigen3::Eigen)
