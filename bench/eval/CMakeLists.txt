# bench/eval: metrics, report writers and run files (truth.csv, estimates.csv); core only.
adt_add_library(eval
  SOURCES json.cc metrics.cc report.cc run_files.cc fault_metrics.cc html_report.cc road_metrics.cc
  PUBLIC_DEPS adt::core nlohmann_json::nlohmann_json)
