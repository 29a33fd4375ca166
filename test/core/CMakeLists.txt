# tests of core: one executable per source file.
adt_add_test(core_stats_test SOURCES stats_test.cc DEPS adt::core)
adt_add_test(core_rng_test SOURCES rng_test.cc DEPS adt::core)
adt_add_test(core_fields_test SOURCES fields_test.cc DEPS adt::core)
adt_add_test(core_csv_test SOURCES csv_test.cc DEPS adt::core)
adt_add_test(core_types_test SOURCES types_test.cc angles_test.cc DEPS adt::core)
adt_add_test(core_antenna_layout_test SOURCES antenna_layout_test.cc DEPS adt::core)
adt_add_test(core_truck_state_test SOURCES truck_state_test.cc DEPS adt::core)
adt_add_test(core_geodesy_test SOURCES geodesy_test.cc DEPS adt::core)
