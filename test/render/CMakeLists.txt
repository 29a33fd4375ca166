# tests of render: pixels, ticks, GL context, golden image, input validation.
adt_add_test(render_ticks_test SOURCES ticks_test.cc DEPS adt::render)
adt_add_test(render_figure_test SOURCES figure_test.cc DEPS adt::render)
adt_add_test(render_road_figure_test SOURCES road_figure_test.cc DEPS adt::render)
if(NOT ADT_GL_BACKEND STREQUAL "off")  # no GL context and no 3-D scene in an ADT_GL=off build
  adt_add_test(render_gl_context_test SOURCES gl_context_test.cc DEPS adt::render)
  adt_add_test(render_scene_3d_test SOURCES scene_3d_test.cc DEPS adt::render)
endif()
adt_add_test(render_gl_backend_test SOURCES gl_backend_test.cc DEPS adt::render)
adt_add_test(render_image_test SOURCES image_test.cc DEPS adt::render)
adt_add_test(render_figures_test SOURCES figures_test.cc DEPS adt::render)
adt_add_test(render_sweep_figures_test SOURCES sweep_figures_test.cc DEPS adt::render)
