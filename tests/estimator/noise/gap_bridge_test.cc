// estimator/noise/gap_bridge.h: the samples missing before each row are
// counted as the readers count them, and bridged by linear interpolation.
#include "estimator/noise/gap_bridge.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "io/kvh_csv.h"
#include "tests/test_util.h"

namespace azt {
namespace {

constexpr double kRateHz = 1000.0;

ImuSample Row(long step, int sequence) {
  ImuSample s;
  s.time_s = static_cast<double>(step) / kRateHz;
  s.sequence = static_cast<std::int16_t>(sequence);
  return s;
}

TEST(SequenceGapCounter, CountsTheCounterStepAcrossItsWrap) {
  SequenceGapCounter gaps(128, kRateHz);
  EXPECT_EQ(gaps.MissingBefore(Row(0, 125)), 0);  // the first row
  EXPECT_EQ(gaps.MissingBefore(Row(1, 126)), 0);
  EXPECT_EQ(gaps.MissingBefore(Row(2, 127)), 0);
  EXPECT_EQ(gaps.MissingBefore(Row(3, 0)), 0);    // the wrap is no gap
  EXPECT_EQ(gaps.MissingBefore(Row(6, 3)), 2);    // 1 and 2 lost
  EXPECT_EQ(gaps.MissingBefore(Row(9, 6)), 2);
}

TEST(SequenceGapCounter, TheTimeStepResolvesGapsLongerThanAPeriod) {
  SequenceGapCounter gaps(128, kRateHz);
  gaps.MissingBefore(Row(0, 10));
  // 11 lost, and one whole counter period: 129 samples, 130 steps.
  EXPECT_EQ(gaps.MissingBefore(Row(130, 12)), 129);
  // Without a rate the counter alone: 1.
  SequenceGapCounter counter_only(128, 0.0);
  counter_only.MissingBefore(Row(0, 10));
  EXPECT_EQ(counter_only.MissingBefore(Row(130, 12)), 1);
}

TEST(SequenceGapCounter, WithoutACounterThreeStepsOrMoreAreAGap) {
  SequenceGapCounter gaps(128, kRateHz);
  EXPECT_EQ(gaps.MissingBefore(Row(0, -1)), 0);
  EXPECT_EQ(gaps.MissingBefore(Row(1, -1)), 0);
  EXPECT_EQ(gaps.MissingBefore(Row(3, -1)), 0);  // 2 steps: jitter, no gap
  EXPECT_EQ(gaps.MissingBefore(Row(6, -1)), 2);  // 3 steps: 2 lost
  EXPECT_EQ(gaps.MissingBefore(Row(16, -1)), 9);
}

// The bridged count is the reader's missing_samples, also where the
// counter and the time step disagree: a step of 70 intervals with the
// counter 4 on is 3 + 128 missing for the readers (a step of half a
// counter period or more decides the periods lost), where azt allan's
// own rule gave 3.
TEST(SequenceGapCounter, CountsWhatTheCsvReaderCounts) {
  const std::string path = test::TempDir() + "/gaps.csv";
  {
    std::ofstream f(path);
    f << "Data rate (Hz): 1000\n"
         "Time (s),Sequence,Gyro X (deg/s),Gyro Y (deg/s),Gyro Z (deg/s),"
         "Accel X (g),Accel Y (g),Accel Z (g)\n";
    const long steps[] = {0, 1, 2, 5, 6, 76, 77, 300, 301, 302};
    const int sequences[] = {0, 1, 2, 5, 6, 10, 11, 112, 113, 114};
    for (int k = 0; k < 10; ++k) {
      f << static_cast<double>(steps[k]) / kRateHz << "," << sequences[k]
        << ",0.1,0.2,0.3,0,0,1\n";
    }
  }
  const ImuLog log = ReadKvhCsv(path, ImuReadOptions());
  ASSERT_EQ(log.samples.size(), 10u);
  ASSERT_GT(log.missing_samples, 0);
  SequenceGapCounter gaps(128, 1000.0);
  long missing = 0;
  std::vector<long> per_row;
  for (const ImuSample& s : log.samples) {
    per_row.push_back(gaps.MissingBefore(s));
    missing += per_row.back();
  }
  EXPECT_EQ(missing, log.missing_samples);
  EXPECT_EQ(per_row[3], 2);
  EXPECT_EQ(per_row[5], 3 + 128);
  EXPECT_EQ(per_row[7], 100 + 128);
}

TEST(BridgeGap, InterpolatesLinearlyBetweenTheNeighbours) {
  std::vector<Eigen::Vector3d> pushed;
  BridgeGap(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(4, 8, -12), 3,
            [&](const Eigen::Vector3d& w) { pushed.push_back(w); });
  ASSERT_EQ(pushed.size(), 3u);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR((pushed[j] - (j + 1) * Eigen::Vector3d(1, 2, -3)).norm(), 0.0,
                1e-15);
  }
  pushed.clear();
  BridgeGap(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(2, 2, 2), 0,
            [&](const Eigen::Vector3d& w) { pushed.push_back(w); });
  EXPECT_TRUE(pushed.empty());
}

}  // namespace
}  // namespace azt
