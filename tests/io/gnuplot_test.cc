#include "io/gnuplot.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace azt {
namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(Gnuplot, WritesDataScriptAndImages) {
  const std::string dir = test::TempDir();
  PlotSpec spec;
  spec.name = "sine";
  spec.title = "a sine's test";
  for (int i = 0; i <= 100; ++i) {
    spec.data += std::to_string(0.1 * i) + " " +
                 std::to_string(std::sin(0.1 * i)) + "\n";
  }
  spec.commands = "set xlabel 't (s)'\nplot $DATA using 1:2 with lines title 'sin'";
  const PlotResult r = WritePlot(dir, spec);
  EXPECT_EQ(ReadAll(r.data_path), spec.data);
  const std::string script = ReadAll(r.script_path);
  EXPECT_NE(script.find("plot '" + dir + "/sine.dat' using 1:2"), std::string::npos)
      << script;
  if (!GnuplotAvailable()) {
    EXPECT_TRUE(r.images.empty());
    EXPECT_NE(r.note.find("gnuplot not found"), std::string::npos);
    GTEST_SKIP() << "gnuplot absent: only data and script checked";
  }
  ASSERT_EQ(r.images.size(), 2u) << r.note;
  // PNG signature and SVG root element.
  EXPECT_EQ(ReadAll(r.images[0]).substr(1, 3), "PNG");
  EXPECT_NE(ReadAll(r.images[1]).find("<svg"), std::string::npos);
}

TEST(Gnuplot, BrokenCommandsAreReportedNotThrown) {
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot absent";
  PlotSpec spec;
  spec.name = "broken";
  spec.title = "broken";
  spec.data = "1 2\n";
  spec.commands = "plot $DATA using 1:2 with nonsense";
  const PlotResult r = WritePlot(test::TempDir(), spec);
  EXPECT_TRUE(r.images.empty());
  EXPECT_NE(r.note.find("gnuplot failed"), std::string::npos);
}

}  // namespace
}  // namespace azt
