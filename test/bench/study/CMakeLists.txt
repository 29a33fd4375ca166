# tests of bench/study
if(TARGET adt::study)
  adt_add_test(study_test SOURCES study_test.cc DEPS adt::study LABELS slow)
  # A driver for running the full study before `adtbench study` is wired: study_run [--quick] [--out DIR].
  add_executable(study_run study_run.cc)
  target_link_libraries(study_run PRIVATE adt::study)
  adt_target_defaults(study_run)
endif()
