azt_test(estimator fft DEPS azt::estimator)
azt_test(estimator psd DEPS azt::estimator)
azt_test(estimator allan DEPS azt::estimator)
# estimator/noise/gap_bridge.h: gaps counted as the readers count them.
azt_test(estimator gap_bridge DEPS azt::estimator)
