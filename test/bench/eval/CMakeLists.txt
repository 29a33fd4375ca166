# tests of bench/eval
adt_add_test(eval_json_test SOURCES json_test.cc DEPS adt::eval)
adt_add_test(eval_run_files_test SOURCES run_files_test.cc DEPS adt::eval)
adt_add_test(eval_metrics_test SOURCES metrics_test.cc DEPS adt::eval)
adt_add_test(eval_report_test SOURCES report_test.cc DEPS adt::eval)
adt_add_test(eval_fault_metrics_test SOURCES fault_metrics_test.cc DEPS adt::eval)
adt_add_test(eval_html_report_test SOURCES html_report_test.cc DEPS adt::eval)
adt_add_test(eval_road_metrics_test SOURCES road_metrics_test.cc DEPS adt::eval)
