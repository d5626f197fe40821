#include "io/file_kind.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "io/kvh_binary.h"
#include "io/log_writer.h"
#include "tests/test_util.h"

namespace azt {
namespace {

TEST(FileKind, FromContent) {
  const std::string dir = test::TempDir();
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name, std::ios::binary) << text;
    return dir + "/" + name;
  };
  {
    KvhCsvWriter w(dir + "/log.dat", 100.0);
    w.Write(ImuSample());
    w.Commit();
  }
  EXPECT_EQ(DetectFileKind(dir + "/log.dat"), FileKind::kKvhCsv);
  const char vector[] =
      "\xFE\x81\xFF\x55\x37\xA9\x6A\x6E\x38\x58\x6C\x1F\xB7\x5B\xF8\x62\xBF\x80"
      "\x3E\x78"
      "\xBB\x65\x0D\x28\x3B\x0A\x37\xAC\x77\x3D\x00\x28\x4B\xFA\x34\xD8";
  EXPECT_EQ(DetectFileKind(write("a.txt", std::string(vector, 36))),
            FileKind::kKvhBinaryA);
  EXPECT_EQ(
      DetectFileKind(write("t.csv", "# station time hz\nTOP 1.0 12.5 100 1\n")),
      FileKind::kTpsText);
  EXPECT_EQ(DetectFileKind(write(
                "g.txt", "*110002+00000000GDEM5415 21.022+0000000003545100\n")),
            FileKind::kGsi16);
  EXPECT_EQ(DetectFileKind(write("g8", "110001+00000001 21.022+12345670\n")),
            FileKind::kGsi8);
  EXPECT_EQ(
      DetectFileKind(write("c.txt", "name: x\nstations: {A: {}}\nsets: []\n")),
      FileKind::kCampaignYaml);
  EXPECT_EQ(DetectFileKind(write("u.txt", "hello world\n")),
            FileKind::kUnknown);
  EXPECT_EQ(DetectFileKind(write("z.bin", std::string("\x01\x00\x02", 3))),
            FileKind::kUnknown);
}

}  // namespace
}  // namespace azt

namespace azt {
namespace {

// A file recognisably meant as TPS text, GSI or KVH CSV goes to its reader
// (which names the bad line) instead of being refused as unknown.
TEST(FileKindField, FilesMeantAsOneKindWithBadLines) {
  const std::string dir = test::TempDir();
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name, std::ios::binary) << text;
    return dir + "/" + name;
  };
  const std::string good = "TOP 30.00 62.56120 100.0012 1\n"
                           "TOP 36.00 62.56121 100.0012 1\n";
  const char* bad_lines[] = {
      "TOP 35,20 62,56123 100,0012 1\n",      // decimal comma
      "TOP 35.20 309.19O629 100.0012 1\n",    // a typo
      "TOP 35.20 62.56123 100.0012 1 ok\n",   // a trailing word
      "station time_s hz_gon v_gon face\n",   // an uncommented header
  };
  for (const char* bad : bad_lines) {
    EXPECT_EQ(DetectFileKind(write("t.txt", bad + good)), FileKind::kTpsText)
        << bad;
  }
  // Wholly comma separated, decimal comma in every line, with a BOM.
  EXPECT_EQ(DetectFileKind(write("c.txt", "TOP,30.0,62.5,100,1\n"
                                          "TOP,36.0,62.5,100,1\n")),
            FileKind::kTpsText);
  EXPECT_EQ(DetectFileKind(write("d.txt", "TOP 30,0 62,5\nTOP 36,0 62,5\n")),
            FileKind::kTpsText);
  EXPECT_EQ(DetectFileKind(write("b.txt", "\xEF\xBB\xBF" + good)),
            FileKind::kTpsText);
  // GSI with a bad word among good ones, and GSI with comment lines.
  const std::string gsi =
      "*110001+0000000000000001 21.022+0000000003545100\n"
      "*110002+0000000000000002 21.022+0000000003545110\n";
  EXPECT_EQ(DetectFileKind(write("g.gsi", gsi + "*11000X+00 21.022+12\n")),
            FileKind::kGsi16);
  EXPECT_EQ(DetectFileKind(write("h.gsi", "# notes\n" + gsi)),
            FileKind::kGsi16);
  // Semicolon and tab separated KVH CSV.
  EXPECT_EQ(DetectFileKind(write("s.csv", "Time (s);Gyro X (deg/s);Accel X "
                                          "(g)\n0;0;1\n")),
            FileKind::kKvhCsv);
  EXPECT_EQ(DetectFileKind(write("tab.csv", "Time (s)\tGyro X (deg/s)\tAccel "
                                            "X (g)\n0\t0\t1\n")),
            FileKind::kKvhCsv);
  // Still unknown: prose, and a campaign-like YAML is still a campaign.
  EXPECT_EQ(DetectFileKind(write("p.txt", "hello world\nthis is prose\n")),
            FileKind::kUnknown);
  EXPECT_EQ(DetectFileKind(write("y.yaml",
                                 "name: x\nstations: {A: {}}\nsets:\n"
                                 "  - {name: s, imu: a.csv, tps: b.txt}\n")),
            FileKind::kCampaignYaml);
}

TEST(FileKindField, UtcTimeText) {
  EXPECT_EQ(UtcTimeText(1765807510.3), "2025-12-15 14:05:10.3 UTC");
  EXPECT_EQ(UtcTimeText(35.2), "");  // a relative time: no date
  EXPECT_EQ(UtcTimeText(std::nan("")), "");
}

}  // namespace
}  // namespace azt
