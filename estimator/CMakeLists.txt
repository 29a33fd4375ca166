# estimator: the paper's per-epoch factor graph. Links core and Ceres only, so it cannot see
# truth (sim/). The synthetic-epoch helper is a separate library for tests and the benchmark.
adt_add_library(estimator
  SOURCES estimator_options.cc robust_kernel.cc factors.cc epoch_problem.cc consistency.cc covariance.cc fault_search.cc epoch_estimator.cc
    smoother_options.cc smoother_factors.cc smoother_chain.cc smoother.cc smoother_method_set.cc
  PUBLIC_DEPS adt::core Ceres::ceres)

adt_add_library(estimator_synthetic
  SOURCES synthetic_epoch.cc
  PUBLIC_DEPS adt::core)

if(ADT_BUILD_BENCHMARKS)
  add_executable(solve_benchmark solve_benchmark.cc)
  target_link_libraries(solve_benchmark PRIVATE adt::estimator adt::estimator_synthetic CLI11::CLI11)
  adt_target_defaults(solve_benchmark)
endif()

if(ADT_BUILD_BENCHMARKS)
  add_executable(smoother_benchmark smoother_benchmark.cc)
  target_link_libraries(smoother_benchmark PRIVATE adt::estimator adt::estimator_synthetic CLI11::CLI11)
  adt_target_defaults(smoother_benchmark)
endif()
