azt_test(estimator chi_square DEPS azt::estimator)
azt_test(estimator batch_statistics DEPS azt::estimator)
