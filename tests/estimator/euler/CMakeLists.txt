azt_test(estimator alignment DEPS azt::estimator)
azt_test(estimator euler_integration DEPS azt::estimator)
azt_test(estimator transfer DEPS azt::estimator)
