# estimator/noise/gap_bridge.h: gaps counted as the readers count them.
azt_test(estimator gap_bridge DEPS azt::estimator)
