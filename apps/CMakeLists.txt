# apps: thin main()s. `adtbench` parses the command line and calls adt::bench.
if(TARGET adt::bench)
  add_executable(adtbench adtbench.cc)
  target_link_libraries(adtbench PRIVATE adt::bench CLI11::CLI11)
  adt_target_defaults(adtbench)
endif()
