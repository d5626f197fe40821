#include "io/log_writer.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "models/angle.h"
#include "tests/test_util.h"

namespace azt {
namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

TEST(LogWriter, CanonicalCsvHeaderAndRow) {
  const std::string path = test::TempDir() + "/log.csv";
  {
    KvhCsvWriter w(path, 250.0);
    ImuSample s;
    s.time_s = 0.004;
    s.omega_ib_c_rad_s = Eigen::Vector3d(DegToRad(0.00132), 0.0, 0.0);
    s.f_ib_c_m_s2 = Eigen::Vector3d(0.0, 0.0, 9.80665);
    s.temperature_c = 31.5f;
    w.Write(s);
    EXPECT_FALSE(Exists(path));  // nothing before Commit
    w.Commit();
  }
  const std::string text = ReadAll(path);
  EXPECT_NE(text.find("Data rate (Hz): 250\n"), std::string::npos);
  EXPECT_NE(text.find("Time (s),Sequence,Gyro X (deg/s),Gyro Y (deg/s),Gyro Z "
                      "(deg/s),Accel X (g),Accel Y (g),Accel Z (g),Temperature "
                      "(C),Status\n"),
            std::string::npos);
  EXPECT_NE(text.find("0.004000,0,0.001320000,0.000000000,0.000000000,"
                      "0.000000000,0.000000000,1.000000000,31.50,119\n"),
            std::string::npos)
      << text;
}

// The writer's fixed-point formatter gives std::to_chars's bytes for
// random values of every magnitude the logs hold, exact ties (k / 2^j),
// values next to ties, carries into the integer part, zeros of both signs
// and what only to_chars handles (large, nan, inf).
TEST(LogWriter, FixedDecimalsAsToChars) {
  std::vector<double> values = {0.0, -0.0, 1e-12, -1e-12, 0.5, -0.5, 1.5,
                                2.5, 0.0009765625, -0.0009765625,
                                0.9999999995, 9.9999999995, -99.9999999996,
                                0.1234567895, 1.6e9 + 0.0000005, 1.7e9 + 0.25,
                                4.1e15, 1e300, std::nan(""), HUGE_VAL,
                                -HUGE_VAL, 5e-324, 123456.7890123455};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200000; ++i) {
    const double v = u(rng) * std::pow(10.0, static_cast<int>(rng() % 16) - 6);
    values.push_back(v);
    values.push_back(std::nextafter(v, 0.0));
  }
  for (int k = -5000; k <= 5000; ++k) {  // exact ties and their neighbours
    const double tie = std::ldexp(static_cast<double>(2 * k + 1), -11);
    values.insert(values.end(), {tie, std::nextafter(tie, 1e9),
                                 std::nextafter(tie, -1e9),
                                 std::ldexp(static_cast<double>(k), -20)});
  }
  long compared = 0;
  for (const double v : values) {
    for (const int decimals : {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}) {
      char buf[400];
      const auto r = std::to_chars(buf, buf + sizeof(buf), v,
                                   std::chars_format::fixed, decimals);
      std::string got;
      AppendFixedDecimal(&got, v, decimals);
      ASSERT_EQ(got, std::string(buf, r.ptr)) << v << " " << decimals;
      ++compared;
    }
  }
  EXPECT_GT(compared, 4000000);
}

TEST(LogWriter, UncommittedLeavesNothing) {
  const std::string path = test::TempDir() + "/never.csv";
  {
    KvhCsvWriter w(path, 250.0);
    w.Write(ImuSample());
  }
  EXPECT_FALSE(Exists(path));
}

TEST(LogWriter, TpsFaceTwoIsWrittenAsFaceTwo) {
  const std::string path = test::TempDir() + "/tps.txt";
  TpsReading a;
  a.station = "TOP";
  a.time_s = 35.2;
  a.hz_rad = GonToRad(62.56123);
  a.v_rad = GonToRad(100.0012);
  TpsReading b = a;
  b.face = 2;
  b.time_s = 41.75;
  WriteTpsText(path, {a, b});
  const std::string text = ReadAll(path);
  EXPECT_NE(text.find("TOP        35.200 62.561230 100.001200 1"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("TOP        41.750 262.561230 299.998800 2"),
            std::string::npos)
      << text;
}

TEST(LogWriter, AtomicFileThrowsOnUnwritableFolder) {
  EXPECT_THROW(AtomicOutputFile("/nonexistent-folder/x.json"),
               std::runtime_error);
}

}  // namespace
}  // namespace azt
