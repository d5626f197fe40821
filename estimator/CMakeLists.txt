# The estimator: Euler baseline, Ceres batch adjustment, statistics, Allan
# deviation. Depends on io and models, never on sim.
azt_library(estimator
  SOURCES
    alignment.cc
    campaign_processing.cc
    allan.cc
    chi_square.cc
    euler_integration.cc
    fft.cc
    frame.cc
    motion_detection.cc
    rest_check.cc
    pipeline.cc
    plausibility.cc
    combination_tests.cc
    preprocess.cc
    network_export.cc
    process_report.cc
    report_html.cc
    psd.cc
    result.cc
    transfer.cc
    batch/batch_report.cc
    batch/model_tests.cc
    batch/calibration.cc
    batch/covariance.cc
    batch/platform_track.cc
    batch/preintegration.cc
    batch/parameters.cc
    batch/problem.cc
    batch/residuals.cc
    batch/results.cc
    batch/snooping.cc
    batch/solve.cc
    batch/states.cc
    batch/statistics.cc
  DEPS azt::io azt::models Ceres::ceres glog::glog)
