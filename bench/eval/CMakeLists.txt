# bench/eval: metrics, report writers and run files (truth.csv, estimates.csv); core only.
adt_add_library(eval
  SOURCES metrics.cc report.cc run_files.cc fault_metrics.cc html_report.cc road_metrics.cc
  PUBLIC_DEPS adt::core
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
