# tests of bench/study
if(TARGET adt::study)
  adt_add_test(study_test SOURCES study_test.cc DEPS adt::study LABELS slow)
  adt_add_test(study_discovery_test SOURCES study_discovery_test.cc DEPS adt::study)
endif()
