azt_test(estimator batch_factors DEPS azt::estimator)
azt_test(estimator batch_statistics DEPS azt::estimator)
azt_test(estimator batch_problem DEPS azt::estimator)
azt_test(estimator batch_montecarlo DEPS azt::estimator)
