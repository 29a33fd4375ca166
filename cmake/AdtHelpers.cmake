# Small helpers shared by every target: warnings, sanitizers, and one test macro.

# adt_target_defaults(<target>): warnings and sanitizer flags, scoped to the target.
function(adt_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
  if(ADT_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# adt_add_library(<name> SOURCES ... DEPS ...): a static library adt_<name> with alias adt::<name>.
function(adt_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(adt_${name} STATIC ${ARG_SOURCES})
  add_library(adt::${name} ALIAS adt_${name})
  target_include_directories(adt_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(adt_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  adt_target_defaults(adt_${name})
endfunction()

# adt_add_test(<name> SOURCES ... DEPS ... [LABELS ...]): one GoogleTest executable per source
# file under test/, registered with ctest by gtest_discover_tests so each TEST is a ctest case.
include(GoogleTest OPTIONAL)
function(adt_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE ADT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  adt_target_defaults(${name})
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
endfunction()
