# tests of sim/gnss
adt_add_test(gauss_markov_test SOURCES gauss_markov_test.cc DEPS adt::gnss)
adt_add_test(gnss_emulator_test SOURCES gnss_emulator_test.cc DEPS adt::gnss)
adt_add_test(gnss_calibration_test SOURCES gnss_calibration_test.cc DEPS adt::gnss)
adt_add_test(gnss_fault_model_test SOURCES fault_model_test.cc DEPS adt::gnss)
adt_add_test(gnss_sky_model_test SOURCES sky_model_test.cc DEPS adt::gnss)
adt_add_test(gnss_wrong_fix_geometry_test SOURCES wrong_fix_geometry_test.cc DEPS adt::gnss)
