// The numbers of the process and Monte Carlo figures (estimator/report/plot_data.h).
#include "estimator/report/plot_data.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "models/angle.h"

namespace azt {
namespace {

TransferResult Transfer(double offset_gon, bool flagged, bool tested,
                        double w) {
  TransferResult t;
  t.set = "s";
  t.from = "A";
  t.to = "B";
  t.orientation_offset_rad = WrapRadSymmetric(GonToRad(offset_gon));
  t.flagged = flagged;
  t.w_tested = tested;
  t.w = w;
  return t;
}

TEST(PlotData, ResidualsToTheMeanOfTheUnflaggedAcrossTheWrap) {
  // Offsets either side of 0/400 gon; the flagged one 20 mgon off.
  const std::vector<TransferResult> t = {
      Transfer(399.9990, false, true, -0.5), Transfer(0.0010, false, true, 0.5),
      Transfer(0.0200, true, true, 4.0), Transfer(0.0000, false, false, 0.0)};
  std::vector<const TransferResult*> p;
  for (const TransferResult& x : t) p.push_back(&x);
  const DirectionResiduals d = ComputeDirectionResiduals(p, GonToRad(0.005));
  EXPECT_EQ(d.accepted, 3);
  EXPECT_NEAR(RadToMgon(WrapRadSymmetric(d.mean_rad)), 0.0, 1e-9);
  ASSERT_EQ(d.residual_mgon.size(), 4u);
  EXPECT_NEAR(d.residual_mgon[0], -1.0, 1e-9);
  EXPECT_NEAR(d.residual_mgon[1], 1.0, 1e-9);
  EXPECT_NEAR(d.residual_mgon[2], 20.0, 1e-9);  // shown, not in the mean
  EXPECT_NEAR(d.residual_mgon[3], 0.0, 1e-9);
  EXPECT_NEAR(d.sd_mgon, 1.0, 1e-9);  // sqrt((1 + 1 + 0) / 2)
  EXPECT_TRUE(d.flagged[2]);
  EXPECT_FALSE(d.flagged[0]);
  EXPECT_DOUBLE_EQ(d.w[2], 4.0);
  EXPECT_TRUE(std::isnan(d.w[3]));  // not tested
}

TEST(PlotData, OneUnflaggedTransferHasNoSd) {
  const std::vector<TransferResult> t = {Transfer(100.0, false, true, 0.1),
                                         Transfer(100.01, true, true, 5.0)};
  const DirectionResiduals d =
      ComputeDirectionResiduals({&t[0], &t[1]}, GonToRad(100.0));
  EXPECT_EQ(d.accepted, 1);
  EXPECT_EQ(d.sd_mgon, 0.0);
  EXPECT_NEAR(d.residual_mgon[1], 10.0, 1e-9);
}

TEST(PlotData, TransfersOfDirectionKeepsResultOrder) {
  ProcessResult r;
  r.transfers = {Transfer(1, false, false, 0), Transfer(2, false, false, 0),
                 Transfer(3, false, false, 0)};
  r.transfers[1].from = "B";
  r.transfers[1].to = "A";
  const auto ab = TransfersOfDirection(r, "A", "B");
  ASSERT_EQ(ab.size(), 2u);
  EXPECT_EQ(ab[0], &r.transfers[0]);
  EXPECT_EQ(ab[1], &r.transfers[2]);
  EXPECT_TRUE(TransfersOfDirection(r, "A", "C").empty());
}

TEST(PlotData, LoopsGroupedByPathWithTheirStatistics) {
  std::vector<LoopMisclosure> loops(4);
  loops[0].stations = {"A", "B", "A"};
  loops[0].misclosure_rad = MgonToRad(1.0);
  loops[1].stations = {"A", "C", "A"};
  loops[1].misclosure_rad = MgonToRad(-2.0);
  loops[2].stations = {"A", "B", "A"};
  loops[2].misclosure_rad = MgonToRad(3.0);
  loops[3].stations = {"A", "B", "A"};
  loops[3].misclosure_rad = MgonToRad(2.0);
  const std::vector<LoopPath> paths = LoopsByPath(loops);
  ASSERT_EQ(paths.size(), 2u);
  EXPECT_EQ(paths[0].path, "A-B-A");
  EXPECT_EQ(paths[1].path, "A-C-A");
  ASSERT_EQ(paths[0].loops.size(), 3u);
  EXPECT_EQ(paths[0].loops[1], &loops[2]);
  const MisclosureStats aba = ComputeMisclosureStats(paths[0].loops);
  EXPECT_EQ(aba.count, 3);
  EXPECT_NEAR(RadToMgon(aba.mean_rad), 2.0, 1e-12);
  EXPECT_NEAR(RadToMgon(aba.sd_rad), 1.0, 1e-12);
  const MisclosureStats aca = ComputeMisclosureStats(paths[1].loops);
  EXPECT_EQ(aca.count, 1);
  EXPECT_EQ(aca.sd_rad, 0.0);  // one loop: no SD
  EXPECT_EQ(ComputeMisclosureStats({}).count, 0);
}

TEST(PlotData, NormalPdf) {
  EXPECT_NEAR(StandardNormalPdf(0.0), 1.0 / std::sqrt(2.0 * kPi), 1e-15);
  EXPECT_NEAR(NormalPdf(3.0, 1.0, 2.0), StandardNormalPdf(1.0) / 2.0, 1e-15);
  EXPECT_DOUBLE_EQ(NormalPdf(1.0 + 0.7, 1.0, 0.3), NormalPdf(1.0 - 0.7, 1.0, 0.3));
  // Integrates to 1 (trapezoid over +-8 sd).
  double sum = 0.0;
  const double h = 0.01;
  for (double x = -8.0; x <= 8.0; x += h) sum += NormalPdf(2.0 + 0.5 * x, 2.0, 0.5) * 0.5 * h;
  EXPECT_NEAR(sum, 1.0, 1e-6);
}

TEST(PlotData, HistogramRangeBinsAndCounts) {
  const std::vector<double> e = {-1.0, 0.0, 0.5, 2.0};
  const ErrorHistogram h = MakeErrorHistogram(e, 0.375, 1.25, 1.0);
  EXPECT_EQ(h.counts.size(), 5u);  // sqrt(4) = 2, at least 5
  EXPECT_NEAR(h.low_mgon, 0.375 - 3.5 * 1.25, 1e-12);
  EXPECT_NEAR(h.high_mgon, 0.375 + 3.5 * 1.25, 1e-12);
  EXPECT_NEAR(h.bin_width_mgon, (h.high_mgon - h.low_mgon) / 5, 1e-12);
  EXPECT_EQ(std::accumulate(h.counts.begin(), h.counts.end(), 0), 4);
  // The predicted curve widens the range when it is the wider one.
  const ErrorHistogram w = MakeErrorHistogram(e, 0.375, 1.25, 10.0);
  EXPECT_NEAR(w.low_mgon, -35.0, 1e-12);
  EXPECT_NEAR(w.high_mgon, 35.0, 1e-12);
  // An error on the upper edge falls into the last bin.
  const ErrorHistogram edge = MakeErrorHistogram({0.0, 1.0}, 0.0, 0.0, 0.0);
  EXPECT_EQ(edge.counts.back(), 1);
  EXPECT_EQ(edge.counts.front(), 1);
  // Equal errors and no curve: a range of 1 mgon around them.
  const ErrorHistogram flat = MakeErrorHistogram({3.0, 3.0}, 3.0, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(flat.low_mgon, 2.5);
  EXPECT_DOUBLE_EQ(flat.high_mgon, 3.5);
  // Many errors: sqrt(n) bins, at most 50.
  EXPECT_EQ(MakeErrorHistogram(std::vector<double>(400, 0.0), 0, 1, 1)
                .counts.size(),
            20u);
  EXPECT_EQ(MakeErrorHistogram(std::vector<double>(10000, 0.0), 0, 1, 1)
                .counts.size(),
            50u);
}

TEST(PlotData, ExpectedCountsAddUpToTheNumberOfErrors) {
  std::vector<double> e(400);
  for (std::size_t i = 0; i < e.size(); ++i) e[i] = std::sin(0.1 * i);
  const ErrorHistogram h = MakeErrorHistogram(e, 0.0, 0.7, 0.7);
  double sum = 0.0;
  for (std::size_t b = 0; b < h.counts.size(); ++b) {
    sum += ExpectedCountPerBin(h, 400, h.low_mgon + (b + 0.5) * h.bin_width_mgon,
                               0.0, 0.7);
  }
  EXPECT_NEAR(sum, 400.0, 2.0);  // midpoint rule over +-3.5 sd
  EXPECT_TRUE(std::isnan(ExpectedCountPerBin(h, 400, 0.0, 0.0, 0.0)));
}

}  // namespace
}  // namespace azt
