#include "io/log_writer.h"

#include <gtest/gtest.h>

#include <cstdio>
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
