adt_add_test(yaml_fields_test SOURCES yaml_fields_test.cc DEPS adt::yaml_fields)
if(TARGET adt::bench)
  adt_add_test(scenario_test SOURCES scenario_test.cc DEPS adt::bench)
  adt_add_test(pipeline_test SOURCES pipeline_test.cc DEPS adt::bench)
  adt_add_test(regress_test SOURCES regress_test.cc DEPS adt::bench)
  adt_add_test(sweep_test SOURCES sweep_test.cc DEPS adt::bench)
  adt_add_test(html_report_browser_test SOURCES html_report_browser_test.cc
    DEPS adt::bench nlohmann_json::nlohmann_json LABELS browser)
endif()
