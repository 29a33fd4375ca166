# tests of io
adt_add_test(gnss_csv_test SOURCES gnss_csv_test.cc DEPS adt::io adt::gnss)
adt_add_test(rtklib_pos_test SOURCES rtklib_pos_test.cc DEPS adt::io adt::gnss_obs)
adt_add_test(nmea_test SOURCES nmea_test.cc DEPS adt::io)
adt_add_test(ubx_test SOURCES ubx_test.cc DEPS adt::io)
adt_add_test(importer_test SOURCES importer_test.cc DEPS adt::io)
