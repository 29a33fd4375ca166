# bench: scenario structs + YAML, the pipeline, sweeps and regression.
add_subdirectory(eval)
