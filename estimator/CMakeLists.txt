# The estimator: the front end shared by every method (campaign processing,
# preprocessing, rest detection and checks, plausibility), the combination
# of transfers into station orientations, and per topic: euler/ (the
# paper's baseline), batch/ (the Ceres adjustment; batch/factors/ holds its
# cost functors, internal), noise/ (Allan deviation, PSD), stats/
# (distributions and adjustment tests), report/ (reports and exports).
# Depends on io and models, never on sim. docs/architecture.md describes the
# layout and the data flow.
azt_library(estimator
  SOURCES
    campaign_processing.cc
    combination_tests.cc
    frame.cc
    motion_detection.cc
    pipeline.cc
    plausibility.cc
    preprocess.cc
    rest_check.cc
    result.cc
    euler/alignment.cc
    euler/euler_integration.cc
    euler/transfer.cc
    batch/calibration.cc
    batch/covariance.cc
    batch/model_tests.cc
    batch/normal_matrix.cc
    batch/platform_track.cc
    batch/preintegration.cc
    batch/parameters.cc
    batch/problem.cc
    batch/residuals.cc
    batch/results.cc
    batch/snooping.cc
    batch/variance_components.cc
    batch/settle.cc
    batch/solve.cc
    batch/states.cc
    noise/allan.cc
    noise/fft.cc
    noise/gap_bridge.cc
    noise/psd.cc
    stats/baarda.cc
    stats/chi_square.cc
    report/batch_report.cc
    report/calibration_report.cc
    report/network_export.cc
    report/plot_data.cc
    report/process_report.cc
    report/report_html.cc
  INTERNAL_HEADERS
    batch/factors
    batch/adjustment.h
    batch/normal_matrix.h
    batch/parameters.h
    batch/settle.h
  DEPS azt::io azt::models Ceres::ceres glog::glog)
