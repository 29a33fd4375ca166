# tests of io
adt_add_test(gnss_csv_test SOURCES gnss_csv_test.cc DEPS adt::io adt::gnss)
