adt_add_test(yaml_fields_test SOURCES yaml_fields_test.cc DEPS adt::yaml_fields)
