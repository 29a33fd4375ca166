# sim/truck: the ODE articulated-truck simulation (truth), its routes, terrain and options.
# ODE stays PRIVATE: only ode_handles.h includes it and no public header includes that.
adt_add_library(truck
  SOURCES ode_handles.cc route.cc route_follower.cc terrain.cc truck_options.cc truck_simulation.cc
  PUBLIC_DEPS adt::core
  PRIVATE_DEPS PkgConfig::ODE)

if(ADT_BUILD_BENCHMARKS)
  add_executable(physics_benchmark physics_benchmark.cc)
  target_link_libraries(physics_benchmark PRIVATE adt::truck CLI11::CLI11)
  adt_target_defaults(physics_benchmark)
  add_executable(route_follower_benchmark route_follower_benchmark.cc)
  target_link_libraries(route_follower_benchmark PRIVATE adt::truck benchmark::benchmark)
  adt_target_defaults(route_follower_benchmark)
endif()
