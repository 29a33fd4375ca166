# bench/study: robustness studies (adtbench study). Added by bench/CMakeLists.txt only when
# adt::bench exists.
adt_add_library(study
  SOURCES study.cc closed_loop_study.cc
  PUBLIC_DEPS adt::bench)
