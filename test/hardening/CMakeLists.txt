# End-to-end hardening tests of the whole bench: absurd-but-valid scenarios, output-directory
# faults, interrupted runs, byte-identical outputs across processes, jobs and shards, and the
# regression inputs found by the fuzzers (fuzz/).
if(TARGET adt::bench)
  # ~25 s in Release (300 short runs, one process each): slow label, run by tools/ci_hardening.sh.
  adt_add_test(absurd_scenario_test SOURCES absurd_scenario_test.cc DEPS adt::bench LABELS slow)
  adt_add_test(run_files_test SOURCES run_files_test.cc DEPS adt::bench)
  adt_add_test(fuzz_regression_test SOURCES fuzz_regression_test.cc DEPS adt::bench)
  # merge on sweeps written without running them (synthetic_sweep.h): its result against the one
  # recorded before merge streamed, and its peak memory against the number of runs (~5 s).
  add_library(adt_synthetic_sweep STATIC synthetic_sweep.cc)
  target_link_libraries(adt_synthetic_sweep PUBLIC adt::bench)
  adt_target_defaults(adt_synthetic_sweep)
  add_executable(make_synthetic_sweep make_synthetic_sweep.cc)
  target_link_libraries(make_synthetic_sweep PRIVATE adt_synthetic_sweep)
  adt_target_defaults(make_synthetic_sweep)
  adt_add_test(merge_test SOURCES merge_test.cc DEPS adt_synthetic_sweep)
  if(TARGET adtbench)
    adt_add_test(determinism_test SOURCES determinism_test.cc DEPS adt::bench)
    target_compile_definitions(determinism_test PRIVATE ADTBENCH_EXE="$<TARGET_FILE:adtbench>")
    add_dependencies(determinism_test adtbench)
    # kill -9 / resume, output ownership, strict inputs through the binary (~10 s in Release).
    adt_add_test(integrity_test SOURCES integrity_test.cc DEPS adt::bench)
    target_compile_definitions(integrity_test PRIVATE ADTBENCH_EXE="$<TARGET_FILE:adtbench>")
    add_dependencies(integrity_test adtbench)
  endif()
endif()
