#include "io/text_format.h"

#include <string>

#include <gtest/gtest.h>

namespace azt {
namespace {

TEST(StrPrintf, NumbersAsPrintfWritesThem) {
  EXPECT_EQ(StrPrintf("%.5f gon", 112.876543), "112.87654 gon");
  EXPECT_EQ(StrPrintf("%.12g", 0.1), "0.1");
  EXPECT_EQ(StrPrintf("%g", -0.0), "-0");
  EXPECT_EQ(StrPrintf("set%02d", 7), "set07");
  EXPECT_EQ(StrPrintf("t = %.2f .. %.2f s (%s)", 1.0, 2.5, "a.csv"),
            "t = 1.00 .. 2.50 s (a.csv)");
  EXPECT_EQ(StrPrintf("%s", ""), "");
}

TEST(StrPrintf, LongerThanTheSmallBufferIsWhole) {
  const std::string name(1000, 'x');
  const std::string s = StrPrintf("file %s line %d", name.c_str(), 42);
  EXPECT_EQ(s.size(), 5 + 1000 + 8);
  EXPECT_EQ(s.substr(0, 6), "file x");
  EXPECT_EQ(s.substr(s.size() - 7), "line 42");
  // Exactly at the boundary of the internal buffer.
  for (std::size_t n : {254u, 255u, 256u, 257u}) {
    EXPECT_EQ(StrPrintf("%s", std::string(n, 'y').c_str()).size(), n) << n;
  }
}

TEST(YamlQuoted, QuotesAndBackslashesEscaped) {
  EXPECT_EQ(YamlQuoted("TOP"), "\"TOP\"");
  EXPECT_EQ(YamlQuoted(""), "\"\"");
  EXPECT_EQ(YamlQuoted("a \"b\" c\\d"), "\"a \\\"b\\\" c\\\\d\"");
}

}  // namespace
}  // namespace azt
