# bench: scenario structs + YAML, the pipeline, sweeps and regression. Composes every module.
add_subdirectory(eval)

adt_add_library(yaml_fields
  SOURCES yaml_fields.cc
  PUBLIC_DEPS adt::core yaml-cpp::yaml-cpp)

# The composing library needs every module; while one is still being built it is skipped.
if(TARGET adt::truck AND TARGET adt::gnss AND TARGET adt::io AND TARGET adt::estimator AND TARGET adt::render)
  adt_add_library(bench
    SOURCES commands.cc import.cc layout_check.cc log_outputs.cc metric_keys.cc observation_source.cc pipeline.cc progress.cc regress.cc reproduce.cc run_dir.cc scenario.cc sweep.cc
            truck_shape.cc
    PUBLIC_DEPS adt::yaml_fields adt::eval adt::truck adt::gnss adt::gnss_obs adt::io adt::estimator adt::render)
  # Checksums of run outputs (run.json): XXH3 from Debian's libxxhash-dev.
  find_library(ADT_XXHASH_LIBRARY xxhash REQUIRED)
  target_link_libraries(adt_bench PRIVATE ${ADT_XXHASH_LIBRARY} nlohmann_json::nlohmann_json)
  add_subdirectory(study)
endif()
