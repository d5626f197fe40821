azt_test(estimator fft DEPS azt::estimator)
azt_test(estimator psd DEPS azt::estimator)
azt_test(estimator allan DEPS azt::estimator)
