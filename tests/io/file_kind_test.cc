#include "io/file_kind.h"

#include <gtest/gtest.h>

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
