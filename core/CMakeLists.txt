# core: types that cross module boundaries, field reflection, named RNG streams, statistics, CSV (fmt),
# WGS84 geodesy (GeographicLib; Debian ships its find module outside CMake's default path).
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
# CSV number formatting: the shortest digits from fmt's Dragonbox (Debian's libfmt-dev).
find_package(fmt REQUIRED)
adt_add_library(core
  SOURCES antenna_layout.cc csv.cc fields.cc geodesy.cc rng.cc stats.cc truck_state.cc types.cc
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS ${GeographicLib_LIBRARIES} fmt::fmt)
target_include_directories(adt_core PRIVATE ${GeographicLib_INCLUDE_DIRS})
