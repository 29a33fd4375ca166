# bench: scenario structs + YAML, the pipeline, sweeps and regression. Composes every module.
add_subdirectory(eval)

adt_add_library(yaml_fields
  SOURCES yaml_fields.cc
  PUBLIC_DEPS adt::core yaml-cpp)
