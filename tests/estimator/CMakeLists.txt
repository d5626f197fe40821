# Tests of the estimator, folder by folder as in estimator/. Test names keep
# the module prefix only ("estimator.allan"), wherever the test lives.
azt_test(estimator preprocess DEPS azt::estimator)
azt_test(estimator motion_detection DEPS azt::estimator)
# Plausibility checks of the inputs (estimator/plausibility.h), both ways.
azt_test(estimator plausibility DEPS azt::estimator)
# Rest detection on the bundled scenarios and on a settling platform
# (simulator as oracle), and the hand-given interval check.
azt_test(estimator rest_detection_sim DEPS azt::estimator azt::sim)
# Declared frames (issue 15): convergence, Laplace, the tunnel portal with
# a grid datum; the Monte Carlo (AZT_FRAME_MC_RUNS, default 10) is long.
azt_test(estimator frame DEPS azt::estimator azt::sim)
set_tests_properties(estimator.frame PROPERTIES
  ENVIRONMENT "GTEST_FILTER=-FrameLong.*")
add_test(NAME estimator.frame_long COMMAND estimator_frame_test
         --gtest_filter=FrameLong.*)
set_tests_properties(estimator.frame_long PROPERTIES LABELS long)

add_subdirectory(euler)
add_subdirectory(batch)
add_subdirectory(noise)
add_subdirectory(stats)
add_subdirectory(report)
