#include "io/kvh_csv.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/errors.h"
#include "io/file_kind.h"
#include "io/log_writer.h"
#include "models/angle.h"
#include "models/imu_noise.h"
#include "tests/test_util.h"

namespace azt {
namespace {

// The writer's quantisation: 9 decimals of deg/s and of g, 6 of s.
constexpr double kGyroQuantRadS = 0.5e-9 * kRadPerDeg * 1.001;
constexpr double kAccelQuantMS2 = 0.5e-9 * kStandardGravityMPerS2 * 1.001;
constexpr double kTimeQuantS = 0.5e-6 * 1.001;

std::vector<ImuSample> MakeSamples(long n, double rate_hz, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gyro(0.0, 0.01), accel(0.0, 0.5);
  std::vector<ImuSample> v(n);
  for (long i = 0; i < n; ++i) {
    v[i].time_s = i / rate_hz;
    v[i].omega_ib_c_rad_s = Eigen::Vector3d(gyro(rng), gyro(rng), gyro(rng));
    v[i].f_ib_c_m_s2 =
        Eigen::Vector3d(accel(rng), accel(rng), 9.8 + accel(rng));
    v[i].temperature_c = 30.0f + 0.01f * static_cast<float>(i % 100);
    v[i].status = kKvhStatusValid;
  }
  return v;
}

void WriteLog(const std::string& path, const std::vector<ImuSample>& v,
              double rate_hz) {
  KvhCsvWriter w(path, rate_hz);
  for (const ImuSample& s : v) w.Write(s);
  w.Commit();
}

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string l;
  while (std::getline(in, l)) lines.push_back(l);
  return lines;
}

void WriteLines(const std::string& path,
                const std::vector<std::string>& lines) {
  std::ofstream out(path);
  for (const std::string& l : lines) out << l << "\n";
}

std::vector<std::string> SplitComma(const std::string& l) {
  std::vector<std::string> f;
  std::stringstream ss(l);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  return f;
}

// Runs ReadKvhCsv and returns the InputError it throws.
InputError ReadError(const std::string& path, const ImuReadOptions& o = {}) {
  try {
    ReadKvhCsv(path, o);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for " << path;
  return InputError(path, 0, "none");
}

void ExpectSame(const std::vector<ImuSample>& want, const ImuLog& got,
                double gyro_tol, double accel_tol) {
  ASSERT_EQ(got.samples.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    ASSERT_NEAR(got.samples[i].time_s, want[i].time_s, kTimeQuantS) << i;
    for (int k = 0; k < 3; ++k) {
      ASSERT_NEAR(got.samples[i].omega_ib_c_rad_s[k],
                  want[i].omega_ib_c_rad_s[k], gyro_tol)
          << i;
      ASSERT_NEAR(got.samples[i].f_ib_c_m_s2[k], want[i].f_ib_c_m_s2[k],
                  accel_tol)
          << i;
    }
  }
}

TEST(KvhCsv, CanonicalRoundTrip) {
  const std::string path = test::TempDir() + "/log.csv";
  const auto want = MakeSamples(5000, 250.0, 1);
  WriteLog(path, want, 250.0);
  const ImuLog log = ReadKvhCsv(path);
  ExpectSame(want, log, kGyroQuantRadS, kAccelQuantMS2);
  EXPECT_EQ(log.nominal_rate_hz, 250.0);
  EXPECT_NEAR(log.measured_rate_hz, 250.0, 1e-6);
  EXPECT_TRUE(log.rate_warning.empty());
  EXPECT_EQ(log.sequence_gaps, 0);
  EXPECT_EQ(log.bad_status_samples, 0);
  EXPECT_TRUE(log.has_temperature);
  EXPECT_NEAR(log.temperature_min_c, 30.0, 1e-6);
  EXPECT_NEAR(log.temperature_max_c, 30.99, 1e-3);
  EXPECT_EQ(log.samples[3].sequence, 3);
  EXPECT_EQ(log.samples[200].sequence, 200 % 128);
}

// The fast decimal path must give exactly what std::from_chars gives, for
// every textual form a log may hold.
TEST(KvhCsv, NumbersExactlyAsFromChars) {
  const std::string path = test::TempDir() + "/numbers.csv";
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<std::string> texts;
  const char* fmts[] = {"%.9f", "%.6f", "%.17g", "%.3e", "%.20f", "%.0f", "%g"};
  for (int i = 0; i < 3000; ++i) {
    char buf[64];
    const double v = u(rng) * std::pow(10.0, static_cast<int>(rng() % 9) - 4);
    std::snprintf(buf, sizeof(buf), fmts[i % 7], v);
    texts.push_back(buf);
  }
  texts.insert(texts.end(),
               {"+1.5", "0", "-0.0", "123456789012345678", "1e-300",
                "9007199254740993", "0.1234567890123456789", ".5", "5."});
  std::vector<std::string> lines = {
      "Time (s),Gyro X (rad/s),Gyro Y (rad/s),Gyro Z "
      "(rad/s),Accel X (m/s^2),Accel Y (m/s^2),Accel Z (m/s^2)"};
  for (size_t i = 0; i < texts.size(); ++i) {
    lines.push_back(std::to_string(i) + "," + texts[i] + ",0,0,0,0," +
                    texts[i]);
  }
  WriteLines(path, lines);
  const ImuLog log = ReadKvhCsv(path);
  ASSERT_EQ(log.samples.size(), texts.size());
  for (size_t i = 0; i < texts.size(); ++i) {
    const std::string& t = texts[i];
    const char* b = t.data() + (t[0] == '+' ? 1 : 0);
    double want = 0.0;
    std::from_chars(b, t.data() + t.size(), want);
    EXPECT_EQ(log.samples[i].omega_ib_c_rad_s.x(), want) << t;
    EXPECT_EQ(log.samples[i].f_ib_c_m_s2.z(), want) << t;
  }
}

// Other units, made from the writer's canonical file by converting its
// numbers: rad/s, delta deg, delta rad, m/s^2 in all three spellings.
TEST(KvhCsv, UnitConversionsRoundTripAgainstWriter) {
  const std::string dir = test::TempDir();
  const double rate_hz = 200.0;
  const auto want = MakeSamples(2000, rate_hz, 3);
  WriteLog(dir + "/canonical.csv", want, rate_hz);
  const std::vector<std::string> canonical = Lines(dir + "/canonical.csv");
  struct Case {
    const char* gyro_unit;
    double from_deg_s;  // factor on the deg/s value
    const char* accel_unit;
    double from_g;
  };
  const double g = kStandardGravityMPerS2;
  const Case cases[] = {
      {"rad/s", kRadPerDeg, "m/s^2", g},
      {"deg", 1.0 / rate_hz, "m/s2", g},
      {"rad", kRadPerDeg / rate_hz, "m/s\xc2\xb2", g},
      {"deg/s", 1.0, "g", 1.0},
  };
  for (const Case& c : cases) {
    std::vector<std::string> lines(canonical.begin(), canonical.begin() + 2);
    lines.push_back(std::string("Rotation format: ") +
                    (std::string(c.gyro_unit).find("/s") == std::string::npos
                         ? "DELTA"
                         : "RATE"));
    std::string header = "Time (s),Sequence";
    for (const char* a : {"X", "Y", "Z"})
      header += std::string(",Gyro ") + a + " (" + c.gyro_unit + ")";
    for (const char* a : {"X", "Y", "Z"})
      header += std::string(",Accel ") + a + " (" + c.accel_unit + ")";
    lines.push_back(header + ",Temperature (C),Status");
    for (size_t i = 4; i < canonical.size(); ++i) {
      std::vector<std::string> f = SplitComma(canonical[i]);
      std::string row = f[0] + "," + f[1];
      char buf[64];
      for (int k = 2; k < 5; ++k) {
        std::snprintf(buf, sizeof(buf), ",%.17g",
                      std::stod(f[k]) * c.from_deg_s);
        row += buf;
      }
      for (int k = 5; k < 8; ++k) {
        std::snprintf(buf, sizeof(buf), ",%.17g", std::stod(f[k]) * c.from_g);
        row += buf;
      }
      lines.push_back(row + "," + f[8] + "," + f[9]);
    }
    const std::string path = dir + "/units.csv";
    WriteLines(path, lines);
    const ImuLog log = ReadKvhCsv(path);
    SCOPED_TRACE(c.gyro_unit);
    // Conversion round-off on top of the writer's quantisation.
    ExpectSame(want, log, kGyroQuantRadS * 1.01, kAccelQuantMS2 * 1.01);
  }
}

TEST(KvhCsv, SequenceOnlyLogTimesFromCounterAndRate) {
  const std::string path = test::TempDir() + "/seq.csv";
  std::vector<std::string> lines = {
      "KVH 1750 IMU", "Data rate (Hz): 100",
      "Sequence,Gyro X (deg/s),Gyro Y (deg/s),Gyro Z "
      "(deg/s),Accel X (g),Accel Y (g),Accel Z (g)"};
  // 300 samples with counter wrap at 128; samples 150..152 lost.
  for (int i = 0; i < 300; ++i) {
    if (i >= 150 && i <= 152) continue;
    lines.push_back(std::to_string(i % 128) + ",0.1,0,0,0,0,1");
  }
  WriteLines(path, lines);
  const ImuLog log = ReadKvhCsv(path);
  ASSERT_EQ(log.samples.size(), 297u);
  EXPECT_EQ(log.sequence_gaps, 1);
  EXPECT_EQ(log.missing_samples, 3);
  ASSERT_EQ(log.gaps.size(), 1u);
  EXPECT_DOUBLE_EQ(log.gaps[0].time_s, 1.49);
  // Times from 0 at 1/rate, the lost samples keep their slots.
  EXPECT_DOUBLE_EQ(log.samples[0].time_s, 0.0);
  EXPECT_DOUBLE_EQ(log.samples[149].time_s, 1.49);
  EXPECT_DOUBLE_EQ(log.samples[150].time_s, 1.53);
  EXPECT_DOUBLE_EQ(log.measured_rate_hz, 100.0);
  EXPECT_NEAR(log.samples[0].omega_ib_c_rad_s.x(), DegToRad(0.1), 1e-18);

  // The campaign rate overrides the preamble.
  ImuReadOptions o;
  o.nominal_rate_hz = 50.0;
  EXPECT_DOUBLE_EQ(ReadKvhCsv(path, o).samples[1].time_s, 0.02);
}

TEST(KvhCsv, SequenceOnlyWithoutRateIsAnError) {
  const std::string path = test::TempDir() + "/seq.csv";
  WriteLines(path,
             {"Sequence,Gyro X (deg/s),Gyro Y (deg/s),Gyro Z (deg/s),Accel X "
              "(g),Accel Y (g),Accel Z (g)",
              "0,0,0,0,0,0,1"});
  const InputError e = ReadError(path);
  EXPECT_NE(e.message().find("no Time column and no data rate"),
            std::string::npos)
      << e.what();
}

// A unit delivering 962.4 Hz at a nominal 1000 Hz (issue 2).
TEST(KvhCsv, MeasuredRateDiffersFromNominal) {
  const std::string path = test::TempDir() + "/slow.csv";
  auto v = MakeSamples(9625, 962.4, 5);
  WriteLog(path, v, 1000.0);
  const ImuLog log = ReadKvhCsv(path);
  EXPECT_EQ(log.nominal_rate_hz, 1000.0);
  // Quantisation of the 6-decimal times over a 10 s span.
  EXPECT_NEAR(log.measured_rate_hz, 962.4, 962.4 * 1e-6);
  EXPECT_EQ(log.rate_warning,
            "measured 962.4 Hz differs from nominal 1000 Hz by -3.76 %");
  EXPECT_EQ(log.sequence_gaps, 0);
}

TEST(KvhCsv, GapsCountedAndLongGapResolvedByTime) {
  const std::string path = test::TempDir() + "/gaps.csv";
  auto all = MakeSamples(2000, 250.0, 9);
  std::vector<ImuSample> kept;
  for (long i = 0; i < 2000; ++i) {
    all[i].sequence = static_cast<std::int16_t>(i % 128);
    if (i == 100 || (i >= 500 && i < 800)) continue;  // 1 and 300 lost
    kept.push_back(all[i]);
  }
  WriteLog(path, kept, 250.0);
  const ImuLog log = ReadKvhCsv(path);
  EXPECT_EQ(log.sequence_gaps, 2);
  EXPECT_EQ(log.missing_samples, 301);
  ASSERT_EQ(log.gaps.size(), 2u);
  EXPECT_NEAR(log.gaps[1].time_s, 499 / 250.0, kTimeQuantS);
  EXPECT_EQ(log.gaps[1].count, 300);
  EXPECT_NEAR(log.measured_rate_hz, 250.0, 1e-6);
}

// Without a Sequence column a gap shows only in the times: a step of 3 or
// more nominal intervals counts, PC time-stamp jitter below that does not.
TEST(KvhCsv, TimeOnlyLogGapsFromTimeSteps) {
  const std::string path = test::TempDir() + "/timeonly.csv";
  std::vector<std::string> lines = {
      "Data rate (Hz): 100",
      "Time (s),Gyro X (deg/s),Gyro Y (deg/s),Gyro Z "
      "(deg/s),Accel X (g),Accel Y (g),Accel Z (g)"};
  char buf[96];
  for (int i = 0; i < 200; ++i) {
    if (i >= 50 && i < 55) continue;  // 5 samples lost
    // Jitter of +-0.9 intervals on every other sample.
    const double jitter_s = (i % 2 == 0 && i != 56) ? 0.009 : 0.0;
    std::snprintf(buf, sizeof(buf), "%.6f,0,0,0,0,0,1", i / 100.0 + jitter_s);
    lines.push_back(buf);
  }
  WriteLines(path, lines);
  const ImuLog log = ReadKvhCsv(path);
  EXPECT_EQ(log.samples.size(), 195u);
  EXPECT_EQ(log.sequence_gaps, 1);
  EXPECT_EQ(log.missing_samples, 5);
  ASSERT_EQ(log.gaps.size(), 1u);
  EXPECT_NEAR(log.gaps[0].time_s, 0.49, 1e-9);
  // (N - 1 + missing) / span: 199 intervals from the first sample (index 0,
  // 9 ms late) to the last (index 199, on time).
  EXPECT_NEAR(log.measured_rate_hz, 199.0 / (1.99 - 0.009), 1e-6);
}

TEST(KvhCsv, BadStatusFlaggedNotDropped) {
  const std::string path = test::TempDir() + "/status.csv";
  auto v = MakeSamples(100, 100.0, 2);
  v[10].status = 0x33;
  v[20].status = 0;
  WriteLog(path, v, 100.0);
  const ImuLog log = ReadKvhCsv(path);
  EXPECT_EQ(log.samples.size(), 100u);
  EXPECT_EQ(log.bad_status_samples, 2);
  ASSERT_EQ(log.bad_status_times_s.size(), 2u);
  EXPECT_DOUBLE_EQ(log.bad_status_times_s[0], 0.1);
  EXPECT_EQ(log.samples[10].status, 0x33);
}

TEST(KvhCsv, AxisRemapApplied) {
  const std::string path = test::TempDir() + "/remap.csv";
  const auto v = MakeSamples(10, 100.0, 4);
  WriteLog(path, v, 100.0);
  ImuReadOptions o;
  o.C_c_sensor = Eigen::Vector3d(1, -1, -1).asDiagonal();
  const ImuLog log = ReadKvhCsv(path, o);
  EXPECT_NEAR(log.samples[3].f_ib_c_m_s2.z(), -v[3].f_ib_c_m_s2.z(),
              kAccelQuantMS2);
  EXPECT_NEAR(log.samples[3].omega_ib_c_rad_s.y(), -v[3].omega_ib_c_rad_s.y(),
              kGyroQuantRadS);
  EXPECT_NEAR(log.samples[3].omega_ib_c_rad_s.x(), v[3].omega_ib_c_rad_s.x(),
              kGyroQuantRadS);
}

TEST(KvhCsv, HeaderByContentColumnsByNameAnyOrder) {
  const std::string path = test::TempDir() + "/order.csv";
  WriteLines(
      path,
      {"Some free text, with commas", "Gyro and accel self test passed", "",
       "STATUS, accel z (G),ACCEL Y (g), Accel X (g),gyro_z (DEG/S),Gyro "
       "Y (deg/s),Gyro X (deg/s),Magnetometer,TIME (s)",
       "119,1,0,0,0.001,0,0,5,1681574030.290810",
       "119,1,0,0,0.001,0,0,5,1681574030.294810"});
  const ImuLog log = ReadKvhCsv(path);
  ASSERT_EQ(log.samples.size(), 2u);
  EXPECT_DOUBLE_EQ(log.samples[0].time_s, 1681574030.290810);  // stays absolute
  EXPECT_NEAR(log.samples[0].f_ib_c_m_s2.z(), kStandardGravityMPerS2, 1e-15);
  EXPECT_NEAR(log.samples[0].omega_ib_c_rad_s.z(), DegToRad(0.001), 1e-18);
  // A double near 1.7e9 s resolves 2.4e-7 s: over one 4 ms interval that is
  // 6e-5 of the rate.
  EXPECT_NEAR(log.measured_rate_hz, 250.0, 0.02);
}

// A broken row of a log, the column and the words its error must give.
struct BrokenRow {
  std::string row;
  int column;
  const char* says;
};

// Each case's row written between `before` and `after` (so that it is
// line before.size() + 1, inside the log: only a truncated last row is
// not an error): ReadKvhCsv names the file, that line, the column and the
// words.
void ExpectBrokenRowsNamed(const std::string& path,
                           const std::vector<std::string>& before,
                           const std::string& after,
                           const std::vector<BrokenRow>& cases) {
  for (const BrokenRow& c : cases) {
    std::vector<std::string> lines = before;
    lines.push_back(c.row);
    lines.push_back(after);
    WriteLines(path, lines);
    const InputError e = ReadError(path);
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), static_cast<int>(before.size() + 1)) << c.row;
    EXPECT_EQ(e.column(), c.column) << c.row << ": " << e.what();
    EXPECT_NE(e.message().find(c.says), std::string::npos)
        << c.row << ": " << e.what();
  }
}

TEST(KvhCsv, BrokenRowsNameFileLineColumn) {
  const std::string dir = test::TempDir();
  const std::string head =
      "Time (s),Sequence,Gyro X (deg/s),Gyro Y (deg/s),Gyro Z (deg/s),Accel X "
      "(g),Accel Y (g),Accel Z (g)";
  // The preamble counts: the broken row is physical line 5.
  ExpectBrokenRowsNamed(
      dir + "/bad.csv",
      {"KVH 1750 IMU", "Data rate (Hz): 100", head, "0.00,0,0,0,0,0,0,1"},
      "0.02,2,0,0,0,0,0,1",
      {{"0.01,1,0,0,0,0,0", 1, "row has 7 fields"},
      {"0.01,1,0,0,0,0,0,1,9", 1, "row has 9 fields"},
      {"0.01,1,0,x,0,0,0,1", 10, "Gyro Y (deg/s): a number expected, got 'x'"},
      {"0.01,1,0,0,nan,0,0,1", 12, "a finite number expected"},
      {"0.01,1,0,0,inf,0,0,1", 12, "a finite number expected"},
      {"0.01,1,0,0,0,0,0,", 18, "Accel Z (g): a number expected"},
      {"0.00,1,0,0,0,0,0,1", 1, "is not after the previous row"},
      {"0.01,128,0,0,0,0,0,1", 6, "Sequence: an integer in 0..127"},
       {"0.01,1,0,0,0,0,0,1.0.0", 18, "a number expected"}});
}

TEST(KvhCsv, SemicolonAndTabSeparatorsAndByteOrderMark) {
  const std::string dir = test::TempDir();
  const std::vector<std::string> comma = {
      "KVH 1750 IMU", "Data rate (Hz): 100",
      "Time (s),Sequence,Gyro X (deg/s),Gyro Y (deg/s),Gyro Z (deg/s),Accel X "
      "(g),Accel Y (g),Accel Z (g)",
      "0.00,0,0.001,-0.002,0.003,0.01,-0.02,1.0",
      "0.01,1,0.004,-0.005,0.006,0.02,-0.03,0.99"};
  WriteLines(dir + "/comma.csv", comma);
  const ImuLog reference = ReadKvhCsv(dir + "/comma.csv");
  ASSERT_EQ(reference.samples.size(), 2u);
  for (const char sep : {';', '\t'}) {
    std::vector<std::string> lines = comma;
    for (std::size_t k = 2; k < lines.size(); ++k)
      for (char& ch : lines[k])
        if (ch == ',') ch = sep;
    lines[0] = "\xEF\xBB\xBF" + lines[0];  // a byte order mark first
    const std::string path = dir + "/sep.csv";
    WriteLines(path, lines);
    EXPECT_EQ(DetectFileKind(path), FileKind::kKvhCsv) << int(sep);
    const ImuLog log = ReadKvhCsv(path);
    ASSERT_EQ(log.samples.size(), 2u) << int(sep);
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_EQ(log.samples[k].time_s, reference.samples[k].time_s);
      EXPECT_EQ(log.samples[k].omega_ib_c_rad_s,
                reference.samples[k].omega_ib_c_rad_s);
      EXPECT_EQ(log.samples[k].f_ib_c_m_s2, reference.samples[k].f_ib_c_m_s2);
    }
  }
  // Semicolons with a decimal comma in the numbers: named as such.
  WriteLines(dir + "/dc.csv",
             {"Time (s);Sequence;Gyro X (deg/s);Gyro Y (deg/s);Gyro Z "
              "(deg/s);Accel X (g);Accel Y (g);Accel Z (g)",
              "0,00;0;0;0;0;0;0;1"});
  const InputError e = ReadError(dir + "/dc.csv");
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.column(), 1);
  EXPECT_NE(e.message().find("decimal comma"), std::string::npos) << e.what();
}

TEST(KvhCsv, TruncatedLastRowIsAWarningAndTheRestIsUsed) {
  const std::string dir = test::TempDir();
  const std::string head =
      "Time (s),Sequence,Gyro X (deg/s),Gyro Y (deg/s),Gyro Z (deg/s),Accel X "
      "(g),Accel Y (g),Accel Z (g)";
  const std::string path = dir + "/cut.csv";
  // A power cut: the last row stops mid-number, without a line end.
  {
    std::ofstream out(path);
    out << "Data rate (Hz): 100\n" << head << "\n0.00,0,0,0,0,0,0,1\n"
        << "0.01,1,0,0,0,0,0,1\n0.02,2,0.00";
  }
  const ImuLog log = ReadKvhCsv(path);
  EXPECT_EQ(log.samples.size(), 2u);
  EXPECT_NE(log.truncation_warning.find(path + ":5:"), std::string::npos)
      << log.truncation_warning;
  EXPECT_NE(log.truncation_warning.find("the 2 rows before it are"),
            std::string::npos);
  // The same short row with its line end and blank lines after it: still
  // the last row, still a warning.
  WriteLines(path, {"Data rate (Hz): 100", head, "0.00,0,0,0,0,0,0,1",
                    "0.01,1,0,0", "", ""});
  EXPECT_NE(ReadKvhCsv(path).truncation_warning.find(":4:"),
            std::string::npos);
  // A complete log has none.
  WriteLines(path, {"Data rate (Hz): 100", head, "0.00,0,0,0,0,0,0,1"});
  EXPECT_TRUE(ReadKvhCsv(path).truncation_warning.empty());
  // A complete last row with a bad value is an error, not a truncation.
  WriteLines(path, {"Data rate (Hz): 100", head, "0.00,0,0,0,0,0,0,1",
                    "0.01,1,0,x,0,0,0,1"});
  EXPECT_EQ(ReadError(path).line(), 4);
}

TEST(KvhCsv, BadHeadersAndPreamble) {
  const std::string dir = test::TempDir();
  const std::string path = dir + "/bad.csv";
  WriteLines(path, {"just text", "more text"});
  EXPECT_NE(ReadError(path).message().find("no header row"), std::string::npos);
  WriteLines(path, {"Time (s),Gyro X (deg/s),Gyro Y (deg/s),Accel X (g),Accel "
                    "Y (g),Accel Z (g)"});
  EXPECT_NE(ReadError(path).message().find("lacks the column(s) Gyro Z"),
            std::string::npos);
  WriteLines(path,
             {"Time (s),Gyro X (deg/h),Gyro Y (deg/h),Gyro Z (deg/h),Accel X "
              "(g),Accel Y (g),Accel Z (g)"});
  const InputError e = ReadError(path);
  EXPECT_NE(e.message().find("unit deg/s, rad/s, deg or rad expected"),
            std::string::npos);
  EXPECT_EQ(e.column(), 10);
  WriteLines(path, {"Data rate (Hz): fast",
                    "Time (s),Gyro X (deg/s),Gyro Y (deg/s),Gyro Z "
                    "(deg/s),Accel X (g),Accel Y (g),Accel Z (g)"});
  EXPECT_EQ(ReadError(path).line(), 1);
  WriteLines(path, {"Rotation format: DELTA", "Data rate (Hz): 10",
                    "Time (s),Gyro X (deg/s),Gyro Y (deg/s),Gyro Z "
                    "(deg/s),Accel X (g),Accel Y (g),Accel Z (g)"});
  EXPECT_NE(ReadError(path).message().find("contradicts"), std::string::npos);
}

TEST(KvhCsv, DeltaAnglesUseMeasuredRate) {
  // Delta angles of a unit at 962.4 Hz with a nominal 1000 Hz: the rate must
  // come out as delta * 962.4, not * 1000.
  const std::string path = test::TempDir() + "/delta.csv";
  std::vector<std::string> lines = {
      "Data rate (Hz): 1000",
      "Time (s),Gyro X (rad),Gyro Y (rad),Gyro Z (rad),Accel "
      "X (g),Accel Y (g),Accel Z (g)"};
  const double true_rate_rad_s = 1e-3;
  char buf[128];
  for (int i = 0; i < 9625; ++i) {
    std::snprintf(buf, sizeof(buf), "%.9f,%.12e,0,0,0,0,1", i / 962.4,
                  true_rate_rad_s / 962.4);
    lines.push_back(buf);
  }
  WriteLines(path, lines);
  const ImuLog log = ReadKvhCsv(path);
  // Time quantisation (1e-9 s over 10 s) bounds the rate error.
  EXPECT_NEAR(log.samples[100].omega_ib_c_rad_s.x(), true_rate_rad_s, 1e-9);
}

TEST(KvhCsv, StreamingReaderMatchesWholeRead) {
  const std::string path = test::TempDir() + "/stream.csv";
  WriteLog(path, MakeSamples(3000, 250.0, 11), 250.0);
  KvhCsvReader reader;
  reader.Open(path);
  EXPECT_GE(reader.EstimatedRows(), 3000u);
  EXPECT_LE(reader.EstimatedRows(), 3000u * 1.1);
  ImuSample s;
  long n = 0;
  while (reader.Next(&s)) ++n;
  EXPECT_EQ(n, 3000);
  EXPECT_NEAR(reader.Summary().measured_rate_hz, 250.0, 1e-6);
}

// The real KVH 1750 record of shared/data, turned into the CSV form.
TEST(KvhCsv, RealKvhRecord) {
  AZT_SKIP_WITHOUT_SHARED_DATA(jsonl, "kvh1750_static_250hz.jsonl");
  std::ifstream in(jsonl);
  const std::string path = test::TempDir() + "/real.csv";
  std::ofstream out(path);
  out << "KVH 1750 IMU\nData rate (Hz): 250\nTime (s),Sequence,Gyro X "
         "(deg/s),Gyro Y "
         "(deg/s),Gyro Z (deg/s),Accel X (m/s^2),Accel Y (m/s^2),Accel Z "
         "(m/s^2)\n";
  std::string line;
  long rows = 0;
  auto value = [&](const std::string& key) {
    const size_t at = line.find("\"" + key + "\":");
    EXPECT_NE(at, std::string::npos) << key;
    return line.substr(at + key.size() + 3,
                       line.find_first_of(",}", at) - at - key.size() - 3);
  };
  while (std::getline(in, line)) {
    out << value("stamp") << "," << std::stol(value("seq")) % 128 << ","
        << value("wx") << "," << value("wy") << "," << value("wz") << ","
        << value("ax") << "," << value("ay") << "," << value("az") << "\n";
    ++rows;
  }
  out.close();
  const ImuLog log = ReadKvhCsv(path);
  EXPECT_EQ(static_cast<long>(log.samples.size()), rows);
  EXPECT_EQ(log.missing_samples, 0);
  // PC time stamps jitter by up to one interval; over 30 s that is < 0.1 %.
  EXPECT_NEAR(log.measured_rate_hz, 250.0, 0.25);
  EXPECT_TRUE(log.rate_warning.empty()) << log.rate_warning;
  double az = 0.0;
  for (const ImuSample& s : log.samples) az += s.f_ib_c_m_s2.z();
  az /= static_cast<double>(log.samples.size());
  // About +1 g up (z up); the record's 9.75 m/s^2 holds tilt and accel bias.
  EXPECT_NEAR(az / kStandardGravityMPerS2, 1.0, 0.01);
  EXPECT_GT(log.samples.front().time_s, 1.6e9);  // absolute Unix time kept
}

// --- Exponent fast path and the two-part read (issue 17) ---

bool SameBits(double a, double b) {
  std::uint64_t x = 0, y = 0;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

// Every field of two logs equal, samples bit for bit.
void ExpectSameLog(const ImuLog& want, const ImuLog& got) {
  ASSERT_EQ(got.samples.size(), want.samples.size());
  for (size_t i = 0; i < want.samples.size(); ++i) {
    const ImuSample& a = want.samples[i];
    const ImuSample& b = got.samples[i];
    ASSERT_TRUE(SameBits(a.time_s, b.time_s)) << i;
    for (int k = 0; k < 3; ++k) {
      ASSERT_TRUE(SameBits(a.omega_ib_c_rad_s[k], b.omega_ib_c_rad_s[k])) << i;
      ASSERT_TRUE(SameBits(a.f_ib_c_m_s2[k], b.f_ib_c_m_s2[k])) << i;
    }
    ASSERT_EQ(std::memcmp(&a.temperature_c, &b.temperature_c,
                          sizeof a.temperature_c),
              0)
        << i;
    ASSERT_EQ(a.status, b.status) << i;
    ASSERT_EQ(a.sequence, b.sequence) << i;
  }
  EXPECT_EQ(got.nominal_rate_hz, want.nominal_rate_hz);
  EXPECT_TRUE(SameBits(got.measured_rate_hz, want.measured_rate_hz));
  EXPECT_EQ(got.rate_warning, want.rate_warning);
  EXPECT_EQ(got.truncation_warning, want.truncation_warning);
  EXPECT_EQ(got.sequence_gaps, want.sequence_gaps);
  EXPECT_EQ(got.missing_samples, want.missing_samples);
  ASSERT_EQ(got.gaps.size(), want.gaps.size());
  for (size_t i = 0; i < want.gaps.size(); ++i) {
    EXPECT_TRUE(SameBits(got.gaps[i].time_s, want.gaps[i].time_s)) << i;
    EXPECT_EQ(got.gaps[i].count, want.gaps[i].count) << i;
  }
  EXPECT_EQ(got.bad_status_samples, want.bad_status_samples);
  EXPECT_EQ(got.bad_status_times_s, want.bad_status_times_s);
  EXPECT_EQ(got.has_temperature, want.has_temperature);
  EXPECT_EQ(got.temperature_min_c, want.temperature_min_c);
  EXPECT_EQ(got.temperature_max_c, want.temperature_max_c);
}

ImuLog OnePass(const std::string& path, const ImuReadOptions& o = {}) {
  return ReadKvhCsvInParts(path, o, 0.5, ~size_t{0});
}
ImuLog TwoParts(const std::string& path, double fraction,
                const ImuReadOptions& o = {}) {
  return ReadKvhCsvInParts(path, o, fraction, 0);
}

// The error of a read, or a failure when there is none.
template <typename Read>
InputError ErrorOf(Read read, const std::string& path) {
  try {
    read();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for " << path;
  return InputError(path, 0, "none");
}

// Fraction of a file's data rows (from the line after the header, line
// `header_line`) that ends `into` bytes into line `line` (1-based).
double FractionInto(const std::string& path, int header_line, int line,
                    int into) {
  const std::vector<std::string> lines = Lines(path);
  long offset = 0, data_begin = 0, total = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (static_cast<int>(i) + 1 == header_line + 1) data_begin = offset;
    if (static_cast<int>(i) + 1 == line) total = offset + into;
    offset += static_cast<long>(lines[i].size()) + 1;
  }
  return (static_cast<double>(total - data_begin) + 0.5) /
         static_cast<double>(offset - data_begin);
}

// Numbers as loggers and spreadsheets write them, read bit for bit as
// strtod reads them, in one pass and in each of two parts.
TEST(KvhCsv, TrickyNumbersBitIdenticalToStrtod) {
  const std::string path = test::TempDir() + "/tricky.csv";
  std::vector<std::string> texts = {
      "-0", "+0", "-0.000000000", "-0.000000000e+00", "+1.5E+02", "1.5e2",
      "-1.320000000e-03", "9.806650000e+00", "1e-320", "4.9e-324",
      "2.2250738585072009e-308", "2.2250738585072014e-308",
      "1.7976931348623157e308", "0.12345678901234567", "1.2345678901234567e+10",
      "9007199254740993", "9007199254740993e-3", "123456789012345678e-5",
      "3.14159265358979323846264338327950288419716939937510",
      "0.000000000000000000000000000000000000001234567890123456789",
      "1e22", "1e23", "1e-22", "1e-23", "8.5e-23", "4.35679e+22", "1.e5",
      ".5e-1", "5e0", "7E-0", "1e0022", "2.5e-0300", "1234567890123456789e-10",
      "-9.999999999e+99", "0.1", "0.2", "0.3", "2.675e-01"};
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const char* fmts[] = {"%.9e", "%.17e", "%.16e", "%.9E", "%+.3e", "%.17g"};
  for (int i = 0; i < 6000; ++i) {
    char buf[64];
    const double v = u(rng) * std::pow(10.0, static_cast<int>(rng() % 41) - 20);
    std::snprintf(buf, sizeof(buf), fmts[i % 6], v);
    texts.push_back(buf);
  }
  std::vector<std::string> lines = {
      "Time (s),Gyro X (rad/s),Gyro Y (rad/s),Gyro Z "
      "(rad/s),Accel X (m/s^2),Accel Y (m/s^2),Accel Z (m/s^2)"};
  for (size_t i = 0; i < texts.size(); ++i) {
    lines.push_back(std::to_string(i) + "," + texts[i] + ",0,0," +
                    texts[(i + 7) % texts.size()] + ",0," + texts[i]);
  }
  WriteLines(path, lines);
  for (const double fraction : {-1.0, 0.01, 0.5, 0.99}) {
    const ImuLog log = fraction < 0 ? OnePass(path) : TwoParts(path, fraction);
    ASSERT_EQ(log.samples.size(), texts.size());
    for (size_t i = 0; i < texts.size(); ++i) {
      const double want = std::strtod(texts[i].c_str(), nullptr);
      const double want7 =
          std::strtod(texts[(i + 7) % texts.size()].c_str(), nullptr);
      ASSERT_TRUE(SameBits(log.samples[i].omega_ib_c_rad_s.x(), want))
          << texts[i] << " fraction " << fraction;
      ASSERT_TRUE(SameBits(log.samples[i].f_ib_c_m_s2.z(), want)) << texts[i];
      ASSERT_TRUE(SameBits(log.samples[i].f_ib_c_m_s2.x(), want7));
    }
  }
  // The signs of zero survive (a fast path that multiplied -0 by a power
  // of ten would keep them too; one that parsed the digits alone would not).
  const ImuLog log = OnePass(path);
  EXPECT_TRUE(std::signbit(log.samples[0].omega_ib_c_rad_s.x()));
  EXPECT_FALSE(std::signbit(log.samples[1].omega_ib_c_rad_s.x()));
  EXPECT_TRUE(std::signbit(log.samples[3].omega_ib_c_rad_s.x()));
}

// The loop-free path for "[+-]I.F[e[+-]X]" (io/kvh_csv.cc, FastDecimal)
// and its edges: 0 to 17 decimals, 1 to 11 integer digits, 0 to 3 exponent
// digits, every column including the last, fields just before the line
// end (LF and CRLF), the file's last row without a line end, and reads in
// 4 MiB blocks, whose bytes past the last line are those of the block
// before (digits there must not be taken for the number's). Every value
// bit for bit that of strtod.
TEST(KvhCsv, FastPathFormsBitIdenticalToStrtod) {
  const std::string path = test::TempDir() + "/fast_forms.csv";
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::string> texts;
  char buf[96];
  for (int i = 0; i < 60000; ++i) {
    const double v = u(rng) * std::pow(10.0, static_cast<int>(rng() % 15) - 7);
    const int decimals = static_cast<int>(rng() % 18);
    switch (i % 5) {
      case 0:
      case 1:
        std::snprintf(buf, sizeof(buf), "%.*e", decimals, v);
        break;
      case 2:
        std::snprintf(buf, sizeof(buf), "%+.*E", decimals % 12,
                      v * (i % 2 ? 1e25 : 1e120));
        break;
      case 3:
        std::snprintf(buf, sizeof(buf), "%.*f", decimals, v * 1e3);
        break;
      default:
        std::snprintf(buf, sizeof(buf), "%.*fe%d", decimals % 9, v,
                      static_cast<int>(rng() % 7) - 3);
    }
    texts.push_back(buf);
  }
  const std::string header =
      "Time (s),Gyro X (rad/s),Gyro Y (rad/s),Gyro Z "
      "(rad/s),Accel X (m/s^2),Accel Y (m/s^2),Accel Z (m/s^2)";
  for (const char* eol : {"\n", "\r\n"}) {
    std::string file = header + eol;
    // Six values a row, the last right before the line end.
    for (size_t i = 0; i < texts.size(); ++i) {
      file += std::to_string(i) + ".25";
      for (size_t k = 0; k < 6; ++k) {
        file += "," + texts[(i + 9973 * k) % texts.size()];
      }
      if (i + 1 < texts.size()) file += eol;  // the last row has none
    }
    std::ofstream(path, std::ios::binary) << file;
    ImuReadOptions blocks, mapped;
    blocks.map_file = false;
    mapped.map_file = true;
    for (const ImuReadOptions& o : {mapped, blocks}) {
      const ImuLog log = OnePass(path, o);
      ASSERT_EQ(log.samples.size(), texts.size());
      for (size_t i = 0; i < texts.size(); ++i) {
        const ImuSample& s = log.samples[i];
        const double got[6] = {s.omega_ib_c_rad_s.x(), s.omega_ib_c_rad_s.y(),
                               s.omega_ib_c_rad_s.z(), s.f_ib_c_m_s2.x(),
                               s.f_ib_c_m_s2.y(),      s.f_ib_c_m_s2.z()};
        for (size_t k = 0; k < 6; ++k) {
          const std::string& t = texts[(i + 9973 * k) % texts.size()];
          ASSERT_TRUE(SameBits(got[k], std::strtod(t.c_str(), nullptr)))
              << t << " row " << i << " column " << k << " map "
              << o.map_file;
        }
        ASSERT_EQ(s.time_s, static_cast<double>(i) + 0.25);
      }
    }
  }
  // Rows alike, the last one shorter and without a line end, a preamble
  // line that makes the rows start at a multiple of their length: in the
  // block buffer the stale bytes after the last row are then those of a
  // row of the first block at the same place: "8901," follows the last
  // row's "7.5" and must not become part of it.
  const size_t row_bytes = 49;
  const size_t pad = row_bytes - (header.size() + 2) % row_bytes;
  std::string file = std::string(pad, 'x') + "\n" + header + "\n";
  const long rows = 100000;  // 4.9 MB: two blocks
  for (long i = 0; i < rows; ++i) {
    std::snprintf(buf, sizeof(buf), "%010.4f", 0.001 * static_cast<double>(i));
    file += buf;
    file += i + 1 < rows ? ",1.25,1.25,1.25,1.25,1.2345678901,1.25\n"
                         : ",1.25,1.25,1.25,1.25,1.25,7.5";
  }
  std::ofstream(path, std::ios::binary) << file;
  ImuReadOptions blocks, mapped;
  blocks.map_file = false;
  mapped.map_file = true;
  for (const ImuReadOptions& o : {mapped, blocks}) {
    const ImuLog log = OnePass(path, o);
    ASSERT_EQ(log.samples.size(), static_cast<size_t>(rows));
    EXPECT_EQ(log.samples.back().f_ib_c_m_s2.z(), 7.5) << o.map_file;
    EXPECT_EQ(log.samples[rows - 2].f_ib_c_m_s2.y(), 1.2345678901);
  }
}

// A log with gaps, bad status, temperatures: two parts split at many
// places (inside a row, at a row start, next to a gap) give the one-pass
// log field for field.
TEST(KvhCsv, TwoPartsGiveTheOnePassLog) {
  const std::string path = test::TempDir() + "/parts.csv";
  auto all = MakeSamples(3000, 250.0, 5);
  std::vector<ImuSample> kept;
  for (long i = 0; i < 3000; ++i) {
    all[i].sequence = static_cast<std::int16_t>(i % 128);
    if (i == 1500 || (i >= 2000 && i < 2300)) continue;  // 1 and 300 lost
    if (i % 700 == 3) all[i].status = 0x33;
    kept.push_back(all[i]);
  }
  WriteLog(path, kept, 250.0);
  const ImuLog want = OnePass(path);
  EXPECT_EQ(want.missing_samples, 301);
  // Header on line 4; sample 1499 on line 1504, 1501 (after the gap) on
  // line 1505.
  std::vector<double> fractions = {0.0, 0.2, 0.5, 0.77, 1.0};
  for (const int into : {0, 1, 9, 30}) {
    fractions.push_back(FractionInto(path, 4, 1505, into));
    fractions.push_back(FractionInto(path, 4, 1504, into));
  }
  for (const double f : fractions) {
    SCOPED_TRACE(f);
    ExpectSameLog(want, TwoParts(path, f));
  }
  // Without a Sequence column the gaps come from the time steps.
  std::vector<std::string> lines = Lines(path);
  for (size_t i = 3; i < lines.size(); ++i) {
    const size_t c1 = lines[i].find(',');
    const size_t c2 = lines[i].find(',', c1 + 1);
    lines[i].erase(c1, c2 - c1);
  }
  lines[3] = "Time (s),Gyro X (deg/s),Gyro Y (deg/s),Gyro Z (deg/s),"
             "Accel X (g),Accel Y (g),Accel Z (g),Temperature (C),Status";
  WriteLines(path, lines);
  const ImuLog want_time_only = OnePass(path);
  EXPECT_EQ(want_time_only.missing_samples, 300);  // the single loss unseen
  for (const int into : {0, 5}) {
    ExpectSameLog(want_time_only,
                  TwoParts(path, FractionInto(path, 4, 2004, into)));
  }
}

// The file mapped into memory or read in 4 MiB blocks (rows across the
// block boundaries): the same log bit for bit, in one pass and in two
// parts, and a bad row beyond the first block named by the same line and
// column.
TEST(KvhCsv, MappedAndBlockReadsGiveTheSameLog) {
  const std::string path = test::TempDir() + "/mapped.csv";
  auto all = MakeSamples(60000, 1000.0, 11);  // ~7 MB: two blocks
  for (long i = 0; i < 60000; ++i) {
    all[i].sequence = static_cast<std::int16_t>(i % 128);
  }
  all.erase(all.begin() + 40000, all.begin() + 40010);  // a gap of 10
  WriteLog(path, all, 1000.0);
  ImuReadOptions blocks, mapped;
  blocks.map_file = false;
  mapped.map_file = true;
  const ImuLog want = OnePass(path, blocks);
  ASSERT_EQ(want.samples.size(), all.size());
  EXPECT_EQ(want.missing_samples, 10);
  ExpectSameLog(want, OnePass(path, mapped));
  ExpectSameLog(want, OnePass(path));
  for (const double f : {0.3, 0.5, 0.9}) {
    SCOPED_TRACE(f);
    ExpectSameLog(want, TwoParts(path, f, mapped));
    ExpectSameLog(want, TwoParts(path, f, blocks));
  }
  std::vector<std::string> lines = Lines(path);
  const size_t bad = 50000;  // past 4 MiB (~115 bytes a row)
  lines[bad].replace(lines[bad].find(',') + 1, 1, "x");
  WriteLines(path, lines);
  for (const ImuReadOptions& o : {mapped, blocks}) {
    const InputError e = ReadError(path, o);
    EXPECT_EQ(e.line(), static_cast<int>(bad + 1));
    EXPECT_EQ(e.column(), static_cast<int>(lines[bad].find(',') + 2));
    const InputError one = ErrorOf([&] { OnePass(path, o); }, path);
    EXPECT_EQ(one.line(), static_cast<int>(bad + 1));
    EXPECT_EQ(one.column(), e.column());
  }
}

// The block buffer starts small and grows for a long line: a row padded
// with blanks to 1 MiB (longer than the first buffer, shorter than the
// limit) is read as any row, in one pass and in two parts; a line of 5 MiB
// is refused with its line number, mapped or in blocks.
TEST(KvhCsv, LongLinesGrowTheBufferUpTo4MiB) {
  const std::string path = test::TempDir() + "/long_lines.csv";
  const std::string head =
      "Time (s),Gyro X (deg/s),Gyro Y (deg/s),Gyro Z (deg/s),Accel X (g),"
      "Accel Y (g),Accel Z (g)";
  std::vector<std::string> lines = {"Data rate (Hz): 100", head};
  for (int i = 0; i < 40000; ++i) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "%.2f,1.5e-3,0,0,0,0,1", i / 100.0);
    lines.push_back(buf);
  }
  const size_t padded = 20002;  // line 20003
  lines[padded].insert(lines[padded].find(',') + 1, std::string(1u << 20, ' '));
  WriteLines(path, lines);
  ImuReadOptions blocks, mapped;
  blocks.map_file = false;
  mapped.map_file = true;
  for (const ImuReadOptions& o : {blocks, mapped}) {
    for (const double f : {-1.0, 0.5}) {
      const ImuLog log = f < 0 ? OnePass(path, o) : TwoParts(path, f, o);
      ASSERT_EQ(log.samples.size(), 40000u) << o.map_file << " " << f;
      EXPECT_EQ(log.samples[padded - 2].omega_ib_c_rad_s.x(),
                DegToRad(1.5e-3));
      EXPECT_EQ(log.samples[padded - 2].time_s, 200.0);
    }
  }
  lines[padded + 5] += std::string(5u << 20, ' ');
  WriteLines(path, lines);
  for (const ImuReadOptions& o : {blocks, mapped}) {
    const InputError e = ErrorOf([&] { OnePass(path, o); }, path);
    EXPECT_EQ(e.line(), static_cast<int>(padded + 6)) << o.map_file;
    EXPECT_NE(e.message().find("longer than 4 MiB"), std::string::npos)
        << e.message();
  }
}

// Rows in KVH's own column order take an unrolled path (no per-column
// dispatch): the same samples, bit for bit, as the same rows with one more
// (ignored) column, which the general loop reads; numbers in every form
// the parsers know (printf %.9e and %.16e, %.20f, fixed, signs, exponent
// letters, blanks around a field). Broken rows in KVH's order are named
// by line, column and field as in any other layout.
TEST(KvhCsv, KvhOrderRowsReadAsAnyOtherLayout) {
  const std::string dir = test::TempDir();
  const std::string head =
      "Time (s),Sequence,Gyro X (deg/s),Gyro Y (deg/s),Gyro Z (deg/s),Accel X "
      "(g),Accel Y (g),Accel Z (g),Temperature (C),Status";
  std::mt19937_64 rng(99);
  std::normal_distribution<double> g(0.0, 5e-3);
  const char* forms[] = {"%.9e", "%.16e", "%.20f", "%.6f", "%+.9E", " %.9e ",
                         "%.3g"};
  std::vector<std::string> kvh = {"Data rate (Hz): 1000", head};
  std::vector<std::string> other = {"Data rate (Hz): 1000", head + ",Note"};
  for (int i = 0; i < 5000; ++i) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.6f,%d", 0.001 * i, i % 128);
    std::string row = buf;
    for (int k = 0; k < 6; ++k) {
      std::snprintf(buf, sizeof(buf), forms[rng() % 7],
                    g(rng) + (k == 5 ? 1.0 : 0.0));
      row += std::string(",") + buf;
    }
    std::snprintf(buf, sizeof(buf), ",%.2f,%d", 30.0 + g(rng), 119);
    row += buf;
    kvh.push_back(row);
    other.push_back(row + ",x");
  }
  WriteLines(dir + "/kvh_order.csv", kvh);
  WriteLines(dir + "/other_order.csv", other);
  for (const double f : {-1.0, 0.5}) {
    const ImuLog a = f < 0 ? OnePass(dir + "/kvh_order.csv")
                           : TwoParts(dir + "/kvh_order.csv", f);
    const ImuLog b = OnePass(dir + "/other_order.csv");
    ASSERT_EQ(a.samples.size(), 5000u);
    ASSERT_EQ(b.samples.size(), 5000u);
    for (size_t i = 0; i < a.samples.size(); ++i) {
      const ImuSample& x = a.samples[i];
      const ImuSample& y = b.samples[i];
      ASSERT_TRUE(SameBits(x.time_s, y.time_s)) << i;
      for (int k = 0; k < 3; ++k) {
        ASSERT_TRUE(SameBits(x.omega_ib_c_rad_s[k], y.omega_ib_c_rad_s[k]))
            << kvh[i + 2];
        ASSERT_TRUE(SameBits(x.f_ib_c_m_s2[k], y.f_ib_c_m_s2[k])) << kvh[i + 2];
      }
      ASSERT_EQ(x.temperature_c, y.temperature_c);
      ASSERT_EQ(x.status, y.status);
      ASSERT_EQ(x.sequence, y.sequence);
    }
  }
  ExpectBrokenRowsNamed(
      dir + "/kvh_order_bad.csv",
      {"Data rate (Hz): 100", head, "0.00,0,0,0,0,0,0,1,31.5,119"},
      "0.02,2,0,0,0,0,0,1,31.5,119",
      {{"0.01,1,0,0,0,0,0,1,31.5", 1, "row has 9 fields"},
      {"0.01,1,0,0,0,0,0,1,31.5,119,7", 1, "row has 11 fields"},
      {"0.01,1,0,x,0,0,0,1,31.5,119", 10, "Gyro Y (deg/s): a number expected"},
      {"0.01,1,0,0,nan,0,0,1,31.5,119", 12, "a finite number expected"},
      {"0.01,128,0,0,0,0,0,1,31.5,119", 6, "Sequence: an integer in 0..127"},
      {"0.01,1,0,0,0,0,0,1,,119", 20, "Temperature (C): a number expected"},
      {"0.01,1,0,0,0,0,0,1,31.5,256", 25, "Status: an integer in 0..255"},
      {"0.01,1,0,0,0,0,0,1,31.5,", 25, "Status: an integer in 0..255"},
       {"0.00,1,0,0,0,0,0,1,31.5,119", 1, "is not after the previous row"}});
}

// A bad row in either part, or on either side of the split, is named by
// its line and column in the file, as in one pass.
TEST(KvhCsv, TwoPartsNameBadRowsByLineAndColumn) {
  const std::string path = test::TempDir() + "/parts_bad.csv";
  const std::string head =
      "Time (s),Sequence,Gyro X (deg/s),Gyro Y (deg/s),Gyro Z (deg/s),Accel X "
      "(g),Accel Y (g),Accel Z (g)";
  for (const int bad_line : {10, 150, 151, 152, 290}) {
    std::vector<std::string> lines = {"Data rate (Hz): 100", head};
    for (int i = 0; i < 300; ++i) {
      char buf[96];
      std::snprintf(buf, sizeof(buf), "%.2f,%d,1.5e-3,0,0,0,0,1", i / 100.0,
                    i % 128);
      lines.push_back(buf);
    }
    lines[bad_line - 1].replace(lines[bad_line - 1].find("1.5e-3"), 6, "1.5e-x");
    WriteLines(path, lines);
    const InputError one = ErrorOf([&] { OnePass(path); }, path);
    EXPECT_EQ(one.line(), bad_line);
    for (const int into : {0, 3, 40}) {
      const double f = FractionInto(path, 2, 151, into);
      const InputError two = ErrorOf([&] { TwoParts(path, f); }, path);
      EXPECT_EQ(two.line(), one.line()) << bad_line << " " << into;
      EXPECT_EQ(two.column(), one.column()) << bad_line;
      EXPECT_EQ(std::string(two.what()), one.what());
    }
  }
  // Time order broken exactly at the split, and a row that is short.
  std::vector<std::string> lines = {"Data rate (Hz): 100", head};
  for (int i = 0; i < 300; ++i) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "%.2f,%d,0,0,0,0,0,1",
                  (i == 150 ? 148 : i) / 100.0, i % 128);
    lines.push_back(buf);
  }
  WriteLines(path, lines);
  const double at_152 = FractionInto(path, 2, 152, 0);
  const InputError order = ErrorOf([&] { TwoParts(path, at_152); }, path);
  EXPECT_EQ(std::string(order.what()),
            ErrorOf([&] { OnePass(path); }, path).what());
  EXPECT_EQ(order.line(), 153);
  lines[150] = "1.49,21";
  WriteLines(path, lines);
  const InputError short_row = ErrorOf([&] { TwoParts(path, at_152); }, path);
  EXPECT_EQ(short_row.line(), 151);
  EXPECT_NE(short_row.message().find("row has 2 fields"), std::string::npos);
}

// A truncated last row in the second part: the warning counts the lines
// and rows of the whole file.
TEST(KvhCsv, TwoPartsTruncatedTail) {
  const std::string path = test::TempDir() + "/parts_cut.csv";
  {
    std::ofstream out(path);
    out << "Data rate (Hz): 100\nTime (s),Sequence,Gyro X (deg/s),Gyro Y "
           "(deg/s),Gyro Z (deg/s),Accel X (g),Accel Y (g),Accel Z (g)\n";
    for (int i = 0; i < 200; ++i) {
      out << i / 100.0 << "," << i % 128 << ",0,0,0,0,0,1\n";
    }
    out << "2.00,72,0.0";
  }
  const ImuLog want = OnePass(path);
  EXPECT_NE(want.truncation_warning.find(":203:"), std::string::npos);
  EXPECT_NE(want.truncation_warning.find("the 200 rows before"),
            std::string::npos);
  ExpectSameLog(want, TwoParts(path, 0.5));
  ExpectSameLog(want, TwoParts(path, 0.999));
}

}  // namespace
}  // namespace azt
