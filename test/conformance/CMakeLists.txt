# The conformance matrix: whole bench runs across routes, terrains, rates and speeds, each cell
# checked against physical and bookkeeping invariants. ctest runs the sample (one case per cell,
# so -j2 spreads them); conformance_matrix runs the full matrix (docs/CONFORMANCE.md).
if(TARGET adt::bench)
  add_library(adt_conformance STATIC conformance_cells.cc)
  target_include_directories(adt_conformance PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(adt_conformance PUBLIC adt::bench)
  adt_target_defaults(adt_conformance)
  adt_add_test(conformance_test SOURCES conformance_test.cc DEPS adt_conformance)
  add_executable(conformance_matrix conformance_matrix.cc)
  target_link_libraries(conformance_matrix PRIVATE adt_conformance)
  adt_target_defaults(conformance_matrix)
endif()
