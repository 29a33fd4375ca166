# tests of io
adt_add_test(gnss_csv_test SOURCES gnss_csv_test.cc DEPS adt::io adt::gnss)
adt_add_test(rtklib_pos_test SOURCES rtklib_pos_test.cc DEPS adt::io adt::gnss_obs)
