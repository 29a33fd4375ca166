# benchmarks: the hand-written 12x12 Gauss-Newton lower bound (gn_lower_bound), the pipeline
# throughput benchmark (pipeline_benchmark: figure8 and haul_road against their targets) and the
# `benchmarks` target, which builds every per-module benchmark and the bench, then runs
# benchmarks/run_benchmarks.sh (docs/PERFORMANCE.md; about 5-10 minutes of machine time).
#
# Two ways in: as a subdirectory of the main tree (`add_subdirectory(benchmarks)` in the top-level
# CMakeLists.txt, inside if(ADT_BUILD_BENCHMARKS)), or standalone against an existing build tree,
# which run_benchmarks.sh does when the main tree does not include this directory:
#   cmake -S benchmarks -B <build>/benchmarks-standalone -DADT_BUILD_DIR=<build>
cmake_minimum_required(VERSION 3.25)

if(NOT DEFINED PROJECT_NAME)
  project(adt_benchmarks LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release)
  endif()
  if(NOT ADT_BUILD_DIR)
    message(FATAL_ERROR "standalone benchmarks/: pass -DADT_BUILD_DIR=<a configured and built adtbench tree>")
  endif()
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(Ceres 2.0 REQUIRED)
  find_package(CLI11 REQUIRED CONFIG)
  add_executable(gn_lower_bound gn_lower_bound.cc)
  target_include_directories(gn_lower_bound PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(gn_lower_bound PRIVATE
    ${ADT_BUILD_DIR}/estimator/libadt_estimator_synthetic.a ${ADT_BUILD_DIR}/estimator/libadt_estimator.a
    ${ADT_BUILD_DIR}/core/libadt_core.a Ceres::ceres Eigen3::Eigen CLI11::CLI11)
  target_compile_options(gn_lower_bound PRIVATE -Wall -Wextra)
  return()
endif()

if(TARGET adt::estimator_synthetic)
  add_executable(gn_lower_bound gn_lower_bound.cc)
  target_link_libraries(gn_lower_bound PRIVATE adt::estimator adt::estimator_synthetic CLI11::CLI11)
  adt_target_defaults(gn_lower_bound)
endif()
# Whole-pipeline throughput of figure8 and haul_road (bench::RunScenario, no plots) against targets.
if(TARGET adt::bench)
  add_executable(pipeline_benchmark pipeline_benchmark.cc)
  target_link_libraries(pipeline_benchmark PRIVATE adt::bench CLI11::CLI11)
  target_compile_definitions(pipeline_benchmark PRIVATE ADT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  adt_target_defaults(pipeline_benchmark)
endif()
if(TARGET adtbench AND TARGET gn_lower_bound AND TARGET physics_benchmark AND TARGET solve_benchmark
   AND TARGET render_benchmark AND TARGET pipeline_benchmark)
  add_custom_target(benchmarks
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_benchmarks.sh ${CMAKE_BINARY_DIR}
    DEPENDS adtbench gn_lower_bound physics_benchmark solve_benchmark render_benchmark pipeline_benchmark
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    USES_TERMINAL
    COMMENT "Running every benchmark (docs/PERFORMANCE.md)")
endif()
