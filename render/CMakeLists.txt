# render: off-screen figures of a run (cairo 2-D figures, a GL 3-D scene) -> PNG/SVG.
# Includes no Ceres or ODE header; draws from adt::RunData. The GL backend is chosen at configure
# time (ADT_GL_BACKEND, see the top-level CMakeLists.txt): an OSMesa build links libOSMesa only,
# never libGL; an EGL build links libEGL + libOpenGL; an `off` build has no 3-D scene.
set(render_sources figure.cc figures.cc gl_context.cc image.cc road_figure.cc sweep_figures.cc synthetic_run.cc ticks.cc)
if(ADT_GL_BACKEND STREQUAL "osmesa")
  list(APPEND render_sources gl_context_osmesa.cc gl_pixels.cc scene_3d.cc)
  set(render_gl_deps PkgConfig::OSMESA)
elseif(ADT_GL_BACKEND STREQUAL "egl")
  list(APPEND render_sources gl_context_egl.cc gl_pixels.cc scene_3d.cc)
  set(render_gl_deps PkgConfig::EGL PkgConfig::OPENGL)
else()
  list(APPEND render_sources gl_context_off.cc)
  set(render_gl_deps)
endif()
adt_add_library(render
  SOURCES ${render_sources}
  PUBLIC_DEPS adt::core
  PRIVATE_DEPS ${render_gl_deps} PkgConfig::CAIRO)

if(ADT_BUILD_BENCHMARKS)
  add_executable(render_benchmark render_benchmark.cc)
  target_link_libraries(render_benchmark PRIVATE adt::render benchmark::benchmark)
  adt_target_defaults(render_benchmark)
endif()
