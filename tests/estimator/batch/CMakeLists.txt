azt_test(estimator batch_factors DEPS azt::estimator)
azt_test(estimator batch_problem DEPS azt::estimator)
# BatchProblemLong.*: whole adjustments repeated, in the optimised build.
set_tests_properties(estimator.batch_problem PROPERTIES
  ENVIRONMENT "GTEST_FILTER=-BatchProblemLong.*")
add_test(NAME estimator.batch_problem_long COMMAND estimator_batch_problem_test
         --gtest_filter=BatchProblemLong.*)
set_tests_properties(estimator.batch_problem_long PROPERTIES LABELS long)
# NormalMatrixCovariance against ceres::Covariance, the rank check both ways.
azt_test(estimator batch_covariance DEPS azt::estimator)
# Its Jacobian and normal matrix: Eigen's sparse operations' bits.
azt_test(estimator normal_matrix DEPS azt::estimator)
azt_test(estimator batch_montecarlo DEPS azt::estimator)
# 60 Monte Carlo runs of the synthetic set: seconds here, minutes under ASan.
set_tests_properties(estimator.batch_montecarlo PROPERTIES LABELS long)
azt_test(estimator batch_heading_change DEPS azt::estimator azt::sim)
# The simulator as oracle (tests may link sim; the estimator library may not).
azt_test(estimator batch_sim_oracle DEPS azt::estimator azt::sim)
set_tests_properties(estimator.batch_sim_oracle PROPERTIES LABELS long)
# azt calibrate against the simulator (calibration.yaml): one seed within
# 3 sigma, observability messages, the prior factor, a shaft with a prior.
azt_test(estimator calibration_sim DEPS azt::estimator azt::sim)
set_tests_properties(estimator.calibration_sim PROPERTIES
  ENVIRONMENT "GTEST_FILTER=-CalibrationEnsemble.*")
# Seeds 2 and 3 within 3 sigma, and the 50-run ensemble: empirical SD vs
# reported sigma.
add_test(NAME estimator.calibration_ensemble COMMAND estimator_calibration_sim_test
         --gtest_filter=CalibrationEnsemble.*)
set_tests_properties(estimator.calibration_ensemble PROPERTIES LABELS long)
# Gauss-Markov bias drift and transport rate (issue 5, "The model").
azt_test(estimator batch_drift DEPS azt::estimator)
azt_test(estimator batch_drift_oracle DEPS azt::estimator azt::sim)
# The noise-free checks run everywhere; the Monte Carlo runs (minutes) in
# the normal build only, labelled long.
set_tests_properties(estimator.batch_drift_oracle PROPERTIES
  ENVIRONMENT "GTEST_FILTER=-*Long.*")
add_test(NAME estimator.batch_drift_oracle_long
         COMMAND estimator_batch_drift_oracle_test --gtest_filter=*Long.*)
set_tests_properties(estimator.batch_drift_oracle_long PROPERTIES LABELS long)
# Model tests that act (issue 11): group tests, snooping stop rule, the
# Euler transfer w-tests, and the issue's three cases on the simulator.
azt_test(estimator model_tests DEPS azt::estimator azt::sim)
set_tests_properties(estimator.model_tests PROPERTIES
  ENVIRONMENT "GTEST_FILTER=-ModelTestsLong.*")
add_test(NAME estimator.model_tests_long COMMAND estimator_model_tests_test
         --gtest_filter=ModelTestsLong.*)
set_tests_properties(estimator.model_tests_long PROPERTIES LABELS long)
# The batch's knot chain: turning rest edges moved into the ride, readings
# in them tied to their own epoch (docs/rests.md).
azt_test(estimator knot_chain DEPS azt::estimator azt::sim)
# The settle modelled in the batch (docs/rests.md): factors against
# numerical derivatives, one settling set (theta, transfer sigma), the rest
# check on the model.
# The factors and the clean rests run everywhere; the adjustments of a
# whole settling set (a second here, 100 s under the sanitizers, whose
# settle path the knot chain tests cover) and the settle model's sigma on
# the batch tests' own synthetic generator (not the simulator: 40 runs,
# AZT_SETTLE_MC_RUNS for more) in the optimised build, labelled long.
azt_test(estimator settle_model DEPS azt::estimator azt::sim)
set(settle_model_long_tests
    "SettleModelLong.*:SettleModel.RecoversTheSettleAndShrinksTheTransferSigma:SettleModel.RestCheckRunsOnTheModel")
set_tests_properties(estimator.settle_model PROPERTIES
  ENVIRONMENT "GTEST_FILTER=-${settle_model_long_tests}")
add_test(NAME estimator.settle_model_long COMMAND estimator_settle_model_test
         --gtest_filter=${settle_model_long_tests})
set_tests_properties(estimator.settle_model_long PROPERTIES LABELS long)

# The longest tests first (ctest starts them in descending COST, seconds
# measured on 2 cores).
set_tests_properties(estimator.batch_drift_oracle_long PROPERTIES COST 90)
set_tests_properties(estimator.calibration_ensemble PROPERTIES COST 60)

# Per-ride transfers from one joint adjustment (issue 15): cross-set
# correlation through the shared scale; the Monte Carlo (AZT_MC_RUNS runs,
# 12 by default) of the turning table and the shaft, labelled long.
# Variance components (the same file): AC noise 2x gives AC factors ~4.
azt_test(estimator batch_joint_transfers DEPS azt::estimator azt::sim)
set_tests_properties(estimator.batch_joint_transfers PROPERTIES
  ENVIRONMENT "GTEST_FILTER=-*Long.*")
add_test(NAME estimator.batch_joint_transfers_long
         COMMAND estimator_batch_joint_transfers_test
         --gtest_filter=*Long.*)
set_tests_properties(estimator.batch_joint_transfers_long PROPERTIES LABELS long)
