azt_test(estimator alignment DEPS azt::estimator)
azt_test(estimator euler_integration DEPS azt::estimator)
azt_test(estimator transfer DEPS azt::estimator)
set_tests_properties(estimator.transfer PROPERTIES
  ENVIRONMENT "GTEST_FILTER=-TransferEnsemble.*")
# Two 40-set ensembles: empirical SD against the predicted sigma.
add_test(NAME estimator.transfer_ensemble COMMAND estimator_transfer_test
         --gtest_filter=TransferEnsemble.*)
set_tests_properties(estimator.transfer_ensemble PROPERTIES LABELS long)
