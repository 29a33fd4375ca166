# tests of sim/gnss_obs (the rnx2rtkp ones run RTKLIB on a few seconds of data)
adt_add_test(orbits_test SOURCES orbits_test.cc DEPS adt::gnss_obs)
adt_add_test(rinex_test SOURCES rinex_test.cc DEPS adt::gnss_obs)
adt_add_test(moving_base_source_test SOURCES moving_base_source_test.cc DEPS adt::gnss_obs)
