#include "io/leica_gsi.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "io/errors.h"
#include "models/angle.h"
#include "tests/test_util.h"

namespace azt {
namespace {

std::string Write(const std::string& text) {
  const std::string path = test::TempDir() + "/top.gsi";
  std::ofstream(path) << text;
  return path;
}

InputError Error(const std::string& text, const GsiReadOptions& o = {}) {
  try {
    ReadLeicaGsi(Write(text), o);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << text;
  return InputError("", 0, "");
}

TEST(LeicaGsi, SpecExample) {
  GsiReadOptions o;
  o.station = "TOP";
  const auto r = ReadLeicaGsi(
      Write("*110002+00000000GDEM5415 21.022+0000000003545100\n"), o);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(RadToGon(r[0].hz_rad), 35.45100, 1e-12);
  EXPECT_EQ(r[0].station, "TOP");
  EXPECT_EQ(r[0].face, 1);
  EXPECT_NEAR(RadToGon(r[0].v_rad), 100.0, 1e-12);  // no V word
  EXPECT_TRUE(std::isnan(r[0].time_s));             // no WI 560
}

TEST(LeicaGsi, AllAngleUnitsAndGsi8) {
  // The same Hz of 123.4567 gon = 111.11103 deg = 111 deg 06' 39.7" =
  // 1975.3072 mil, in each unit code (GSI-8 words).
  const auto r = ReadLeicaGsi(Write("110001+00000001 21.022+12345670\n"
                                    "110002+00000002 21.023+11111103\n"
                                    "110003+00000003 21.024+11106397\n"
                                    "110004+00000004 21.025+19753072\n"),
                              {});
  ASSERT_EQ(r.size(), 4u);
  EXPECT_NEAR(RadToGon(r[0].hz_rad), 123.4567, 1e-12);
  EXPECT_NEAR(RadToGon(r[1].hz_rad), 123.4567, 1e-5);  // 5 decimals of deg
  EXPECT_NEAR(RadToGon(r[2].hz_rad), 123.4567, 5e-5);  // 0.1" = 3e-5 gon
  EXPECT_NEAR(RadToGon(r[3].hz_rad), 123.4567, 1e-5);  // 1e-4 mil
}

TEST(LeicaGsi, FaceTwoTimeDistanceAndPeriods) {
  const std::string text =
      "*110001+0000000000000AC1 21.022+0000000003545100 "
      "22.022+0000000010000120 "
      "31..00+0000000000012345 560.00+0000000000101530\n"
      "*110002+0000000000000AC1 21.022+0000000023545130 "
      "22.022+0000000029999870 "
      "31..06+0000000000123456 560.00+0000000000101545\n"
      "*410003+000000000000CODE 42....+0000000000000007\n"
      "*110004+0000000000000AC1 21.022+0000000003545200 "
      "31..08+0000000001234567\n";
  GsiReadOptions o;
  o.station = "BOTTOM";
  o.periods = {1, 1, 3};
  const auto r = ReadLeicaGsi(Write(text), o);
  ASSERT_EQ(r.size(), 3u);  // the code block is not a reading
  EXPECT_DOUBLE_EQ(r[0].time_s, 10 * 3600 + 15 * 60 + 30);
  EXPECT_EQ(r[1].face, 2);
  EXPECT_NEAR(RadToGon(r[1].hz_rad), 35.45130, 1e-12);
  EXPECT_NEAR(RadToGon(r[1].v_rad), 100.00130, 1e-12);
  EXPECT_EQ(r[2].period, 3);
  EXPECT_EQ(r[2].source_line, 4);
  o.periods = {1, 2};
  EXPECT_NE(
      Error(text, o).message().find("gives 2 periods but the file holds 3"),
      std::string::npos);
}

TEST(LeicaGsi, Errors) {
  const InputError unit =
      Error("*110001+0000000000000001 21.029+0000000003545100\n");
  EXPECT_EQ(unit.line(), 1);
  EXPECT_EQ(unit.column(), 26 + 5);
  EXPECT_NE(unit.message().find("angle unit code '9'"), std::string::npos)
      << unit.what();
  EXPECT_NE(Error("*110001+0000000000000001 21.022+00000000035451\n")
                .message()
                .find("word of 23"),
            std::string::npos);
  EXPECT_NE(Error("*110001+0000000000000001 21.022+00000000035451X0\n")
                .message()
                .find("digits expected"),
            std::string::npos);
  EXPECT_NE(Error("*110001+0000000000000001 21.022+0000000043545100\n")
                .message()
                .find("outside [0, 400)"),
            std::string::npos);
  EXPECT_NE(Error("110001+00000001 21.024+11160000\n")
                .message()
                .find("minutes or seconds"),
            std::string::npos);
  EXPECT_NE(Error("110001+00000001 21.022+10000000 560.00+00256000\n")
                .message()
                .find("time of day"),
            std::string::npos);
  EXPECT_NE(Error("110001+00000001 21.022 10000000\n").message().find("sign"),
            std::string::npos);
}

}  // namespace
}  // namespace azt

namespace azt {
namespace {

TEST(LeicaGsiField, TimesAcrossMidnightKeepIncreasing) {
  const auto r = ReadLeicaGsi(
      Write("*110001+0000000000000001 21.022+0000000003545100 "
            "560.00+0000000000235950\n"
            "*110002+0000000000000002 21.022+0000000003545110 "
            "560.00+0000000000000010\n"
            "*110003+0000000000000003 21.022+0000000003545120 "
            "560.00+0000000000000130\n"),
      {"TOP", {}, {}});
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].time_s, 23 * 3600 + 59 * 60 + 50);
  EXPECT_EQ(r[1].time_s, 86400 + 10);  // 00:00:10 of the next day
  EXPECT_EQ(r[2].time_s, 86400 + 90);
  // A small step back (a clock corrected by a minute) is no new day.
  const auto s = ReadLeicaGsi(
      Write("*110001+0000000000000001 21.022+0000000003545100 "
            "560.00+0000000000120100\n"
            "*110002+0000000000000002 21.022+0000000003545110 "
            "560.00+0000000000120000\n"),
      {"TOP", {}, {}});
  EXPECT_EQ(s[1].time_s, 12 * 3600);
}

TEST(LeicaGsiField, CommentsByteOrderMarkAndExcludedLines) {
  const std::string path =
      Write("\xEF\xBB\xBF# station TOP, instrument TS60\n"
            "*110001+0000000000000001 21.022+0000000003545100\n"
            "*110002+000000000000000X 21.022+00000000035451O0\n"  // excluded
            "# the next is good again\n"
            "*110003+0000000000000003 21.022+0000000003545120\n");
  GsiReadOptions o;
  o.station = "TOP";
  o.skip_lines = {3};
  const auto r = ReadLeicaGsi(path, o);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].source_line, 2);
  EXPECT_EQ(r[1].source_line, 5);
  EXPECT_NEAR(RadToGon(r[1].hz_rad), 35.4512, 1e-9);
  // Not excluded, the bad word is named with its line and column.
  o.skip_lines.clear();
  try {
    ReadLeicaGsi(path, o);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_GT(e.column(), 0);
  }
  // Excluding a comment line is an error.
  o.skip_lines = {4};
  EXPECT_THROW(ReadLeicaGsi(path, o), InputError);
}

}  // namespace
}  // namespace azt
