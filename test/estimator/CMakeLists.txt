# tests of estimator
# Links bench and sim to compare the estimator's defaults with the default scenarios (the
# estimator itself links neither).
adt_add_test(estimator_options_test SOURCES estimator_options_test.cc DEPS adt::estimator adt::bench)
adt_add_test(estimator_factors_test SOURCES factors_test.cc DEPS adt::estimator)
adt_add_test(estimator_epoch_estimator_test SOURCES epoch_estimator_test.cc
  DEPS adt::estimator adt::estimator_synthetic)
adt_add_test(estimator_solver_test SOURCES solver_test.cc DEPS adt::estimator adt::estimator_synthetic)
adt_add_test(estimator_defences_test SOURCES defences_test.cc DEPS adt::estimator adt::estimator_synthetic)
adt_add_test(estimator_covariance_test SOURCES covariance_test.cc DEPS adt::estimator adt::estimator_synthetic)
adt_add_test(estimator_fault_search_test SOURCES fault_search_test.cc DEPS adt::estimator adt::estimator_synthetic)
adt_add_test(estimator_smoother_factors_test SOURCES smoother_factors_test.cc DEPS adt::estimator)
adt_add_test(estimator_smoother_chain_test SOURCES smoother_chain_test.cc DEPS adt::estimator)
adt_add_test(estimator_smoother_test SOURCES smoother_test.cc DEPS adt::estimator adt::estimator_synthetic)
adt_add_test(estimator_smoother_options_test SOURCES smoother_options_test.cc DEPS adt::estimator)
