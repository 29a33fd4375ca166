# apps: thin main()s. `adtbench` parses the command line and calls adt::bench.
if(TARGET adt::bench AND TARGET adt::study)
  add_executable(adtbench adtbench.cc)
  target_link_libraries(adtbench PRIVATE adt::bench adt::study CLI11::CLI11)
  adt_target_defaults(adtbench)
endif()
