#include "io/tps_text.h"

#include <gtest/gtest.h>

#include <fstream>

#include "io/errors.h"
#include "io/log_writer.h"
#include "models/angle.h"
#include "tests/test_util.h"

namespace azt {
namespace {

std::string Write(const std::string& text) {
  const std::string path = test::TempDir() + "/tps.txt";
  std::ofstream(path) << text;
  return path;
}

InputError Error(const std::string& text) {
  const std::string path = Write(text);
  try {
    ReadTpsText(path);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    return e;
  }
  ADD_FAILURE() << "no error for " << text;
  return InputError("", 0, "");
}

TEST(TpsText, SpecExampleReducedToFaceOne) {
  const auto r =
      ReadTpsText(Write("# station  time_s   hz_gon      v_gon      face\n"
                        "TOP        35.20    62.56123    100.0012   1\n"
                        "TOP        41.75    262.56131   299.9990   2\n"
                        "\n"
                        "BOTTOM     50       399.99999  # v and face default\n"
                        "BOTTOM     51       100.0      300   2\n"));
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r[0].station, "TOP");
  EXPECT_DOUBLE_EQ(r[0].time_s, 35.2);
  EXPECT_NEAR(RadToGon(r[0].hz_rad), 62.56123, 1e-12);
  EXPECT_NEAR(RadToGon(r[1].hz_rad), 62.56131, 1e-12);
  EXPECT_NEAR(RadToGon(r[1].v_rad), 100.0010, 1e-12);
  EXPECT_EQ(r[1].face, 2);
  EXPECT_EQ(r[1].source_line, 3);
  EXPECT_NEAR(RadToGon(r[2].v_rad), 100.0, 1e-12);
  EXPECT_EQ(r[2].face, 1);
  // Face II at Hz 100 gon reduces across the 0/400 wrap to 300 gon.
  EXPECT_NEAR(RadToGon(r[3].hz_rad), 300.0, 1e-12);
}

TEST(TpsText, RoundTripWithWriter) {
  std::vector<TpsReading> in(2);
  in[0].station = "A";
  in[0].time_s = 1.5;
  in[0].hz_rad = GonToRad(399.9);
  in[1] = in[0];
  in[1].face = 2;
  in[1].hz_rad = GonToRad(150.0);
  in[1].v_rad = GonToRad(99.5);
  const std::string path = test::TempDir() + "/w.txt";
  WriteTpsText(path, in);
  const auto out = ReadTpsText(path);
  ASSERT_EQ(out.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    // The writer prints 6 decimals of gon.
    EXPECT_NEAR(RadToGon(out[k].hz_rad), RadToGon(in[k].hz_rad), 5e-7);
    EXPECT_NEAR(RadToGon(out[k].v_rad), RadToGon(in[k].v_rad), 5e-7);
    EXPECT_EQ(out[k].face, in[k].face);
  }
}

TEST(TpsText, ErrorsNameLineAndColumn) {
  const InputError bad_number = Error("# c\nTOP 1.0 6x2.5\n");
  EXPECT_EQ(bad_number.line(), 2);
  EXPECT_EQ(bad_number.column(), 9);
  EXPECT_NE(bad_number.message().find("hz_gon: a number expected"),
            std::string::npos);
  EXPECT_NE(Error("TOP 1 10 100 3\n").message().find("face: 1 or 2 expected"),
            std::string::npos);
  EXPECT_NE(Error("TOP 1 400 100\n").message().find("outside [0, 400)"),
            std::string::npos);
  EXPECT_NE(Error("TOP 1 -0.1 100\n").message().find("outside [0, 400)"),
            std::string::npos);
  EXPECT_NE(Error("TOP 1 10 0\n").message().find("outside (0, 400)"),
            std::string::npos);
  EXPECT_NE(Error("TOP 1 10 400\n").message().find("outside (0, 400)"),
            std::string::npos);
  EXPECT_NE(Error("TOP 1 10 300\n").message().find("contradicts"),
            std::string::npos);
  EXPECT_NE(Error("TOP 1 10 nan\n").message().find("a number expected"),
            std::string::npos);
  EXPECT_NE(Error("TOP 1\n").message().find("expected 3 to 5"),
            std::string::npos);
  EXPECT_NE(Error("TOP 1 2 3 1 6\n").message().find("expected 3 to 5"),
            std::string::npos);
}

}  // namespace
}  // namespace azt

namespace azt {
namespace {

// The mistakes of hand-edited files: each names line, column and cause.
TEST(TpsTextField, BadLinesNameLineColumnAndCause) {
  struct Case {
    std::string line;
    int column;
    const char* says;
  };
  const Case cases[] = {
      {"TOP 35,20 62.56123 100.0012 1", 5, "a decimal comma"},
      {"TOP 35.20 62,56123 100.0012 1", 11, "decimal point, 62.56123"},
      {"TOP 35.20 309.19O629 100.0012 1", 11, "'O' at position 7"},
      {"TOP 35.20 62.56123 100.0012 1 ok", 31, "6 fields"},
      {"TOP,35.20,62.56123,100.0012,1", 4, "separated by ','"},
      {"TOP;35.20;62.56123", 4, "separated by ';'"},
  };
  for (const Case& c : cases) {
    const InputError e = Error("# station time_s hz_gon v_gon face\n"
                               "TOP 30.00 62.56120 100.0012 1\n" +
                               c.line + "\n");
    EXPECT_EQ(e.line(), 3) << c.line;
    EXPECT_EQ(e.column(), c.column) << c.line << ": " << e.what();
    EXPECT_NE(e.message().find(c.says), std::string::npos) << e.what();
  }
  // An uncommented header line.
  const InputError h = Error("station time_s hz_gon v_gon face\n"
                             "TOP 30.00 62.56120 100.0012 1\n");
  EXPECT_EQ(h.line(), 1);
  EXPECT_NE(h.message().find("a header line?"), std::string::npos);
  EXPECT_NE(h.message().find("'#'"), std::string::npos);
}

TEST(TpsTextField, ByteOrderMarkAndWindowsLineEnds) {
  const auto r = ReadTpsText(
      Write("\xEF\xBB\xBFTOP 35.20 62.56123 100.0012 1\r\nBOTTOM 40 1.5\r\n"));
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].station, "TOP");  // not "\xEF\xBB\xBFTOP"
  EXPECT_EQ(r[1].station, "BOTTOM");
  EXPECT_NEAR(RadToGon(r[1].hz_rad), 1.5, 1e-12);
}

TEST(TpsTextField, ExcludedLinesAreNotParsed) {
  const std::string path = Write(
      "# comment\n"
      "TOP 30.00 62.56120 100.0012 1\n"
      "TOP 35,20 62,56123 100,0012 1\n"  // line 3: malformed, excluded
      "TOP 40.00 62.56125 100.0012 1\n");
  const auto r = ReadTpsText(path, {3});
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].source_line, 2);
  EXPECT_EQ(r[1].source_line, 4);
  // Excluding a comment line or a line beyond the end is an error.
  EXPECT_THROW(ReadTpsText(path, {1}), InputError);
  try {
    ReadTpsText(path, {3, 9});
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 9);
    EXPECT_NE(e.message().find("only 4 lines"), std::string::npos);
  }
}

}  // namespace
}  // namespace azt
