# fuzz: libFuzzer targets for the bench's text inputs (scenario YAML, --set overrides, sweep YAML,
# gnss.csv). Only with clang and -DADT_BUILD_FUZZERS=ON; tools/ci_hardening.sh configures the tree
# (clang, ADT_SANITIZE=ON so ASan+UBSan cover every library, -fsanitize=fuzzer-no-link for coverage).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "fuzz/: libFuzzer needs clang (CMAKE_CXX_COMPILER=clang++); fuzzers skipped")
  return()
endif()

function(adt_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  adt_target_defaults(${name})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

adt_add_fuzzer(gnss_csv_fuzzer DEPS adt::io)
adt_add_fuzzer(rtklib_pos_fuzzer DEPS adt::io)
adt_add_fuzzer(nmea_fuzzer DEPS adt::io)
adt_add_fuzzer(ubx_fuzzer DEPS adt::io)
if(TARGET adt::bench)
  adt_add_fuzzer(scenario_fuzzer DEPS adt::bench)
  adt_add_fuzzer(override_fuzzer DEPS adt::bench)
  adt_add_fuzzer(sweep_fuzzer DEPS adt::bench)
endif()
