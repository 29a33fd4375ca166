# render: off-screen figures of a run (cairo 2-D figures, OSMesa 3-D scene) -> PNG/SVG.
# Includes no Ceres or ODE header; draws from adt::RunData. Links libOSMesa only, never libGL.
adt_add_library(render
  SOURCES figure.cc figures.cc gl_context.cc image.cc scene_3d.cc sweep_figures.cc synthetic_run.cc ticks.cc
  PUBLIC_DEPS adt::core
  PRIVATE_DEPS PkgConfig::OSMESA PkgConfig::CAIRO)

if(ADT_BUILD_BENCHMARKS)
  add_executable(render_benchmark render_benchmark.cc)
  target_link_libraries(render_benchmark PRIVATE adt::render benchmark::benchmark)
  adt_target_defaults(render_benchmark)
endif()
