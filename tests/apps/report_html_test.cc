// report.html of `azt process --out`: one self-contained page (no scripts,
// no external styles or images), the report's order (header, status,
// summary, figures, details), the plots inline as SVG; rendered in a real
// headless browser (Debian's chromium) to an A4 PDF and a screenshot of the
// expected size, with the plots present in the rendering. The rendering
// part skips with a message where chromium is not installed.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace azt {
namespace {

namespace fs = std::filesystem;

int Shell(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::size_t Count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = s.find(what); at != std::string::npos;
       at = s.find(what, at + what.size())) {
    ++n;
  }
  return n;
}

// One simulated set of the vertical shaft, processed with --out.
class ReportHtml : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const char* tmp = std::getenv("TMPDIR");
    dir_ = new std::string(std::string(tmp ? tmp : "/tmp") +
                           "/azt_test_ReportHtml_" +
                           std::to_string(::getpid()));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    const std::string azt = AZT_BINARY;
    const std::string scenario =
        std::string(AZT_SOURCE_DIR) + "/examples/scenarios/vertical_shaft.yaml";
    ASSERT_EQ(Shell(azt + " simulate " + scenario + " --out " + *dir_ +
                  "/sim --sets 2 --seed 5 >/dev/null 2>&1"),
              0);
    ASSERT_EQ(Shell(azt + " process " + *dir_ + "/sim/campaign.yaml --out " +
                  *dir_ + "/out >/dev/null 2>&1"),
              0);
    html_ = new std::string(Slurp(*dir_ + "/out/report.html"));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete html_;
  }
  static bool GnuplotDrew() {
    return fs::is_regular_file(*dir_ + "/out/heading.svg");
  }
  static std::string* dir_;
  static std::string* html_;
};
std::string* ReportHtml::dir_ = nullptr;
std::string* ReportHtml::html_ = nullptr;

TEST_F(ReportHtml, SelfContainedInTheReportsOrder) {
  const std::string& h = *html_;
  ASSERT_FALSE(h.empty());
  EXPECT_EQ(h.rfind("<!DOCTYPE html>", 0), 0u);
  // Nothing loaded from elsewhere: no scripts, links, sources, imports or
  // remote urls (the SVG namespace declarations are names, not loads).
  EXPECT_EQ(Count(h, "<script"), 0u);
  EXPECT_EQ(Count(h, "<link"), 0u);
  EXPECT_EQ(Count(h, " src="), 0u);
  EXPECT_EQ(Count(h, "@import"), 0u);
  EXPECT_EQ(Count(h, "url(http"), 0u);
  EXPECT_EQ(Count(h, "href=\"http"), 0u);
  EXPECT_EQ(Count(h, "href='http"), 0u);
  EXPECT_NE(h.find("@page { size: A4"), std::string::npos);
  // Header, status, summary, figures, details, in this order.
  const std::size_t header = h.find("SHA-256");
  const std::size_t status = h.find("status: model tests passed");
  const std::size_t stations = h.find("Station orientations");
  const std::size_t transfers = h.find("Transfers (each from its own ride)");
  const std::size_t figures = h.find("<h2>Figures</h2>");
  const std::size_t details = h.find("Details (report.txt)");
  ASSERT_NE(header, std::string::npos);
  ASSERT_NE(status, std::string::npos);
  ASSERT_NE(details, std::string::npos);
  EXPECT_LT(header, status);
  EXPECT_LT(status, stations);
  EXPECT_LT(stations, transfers);
  EXPECT_LT(transfers, figures);
  EXPECT_LT(figures, details);
  // Every input file with its digest, as in report.txt.
  EXPECT_EQ(Count(h, "_imu.csv</td>"), 2u);
  EXPECT_NE(h.find(">BOTTOM<"), std::string::npos);
  if (!GnuplotDrew()) {
    GTEST_SKIP() << "gnuplot not installed: report.html has no figures "
                    "(install gnuplot-nox)";
  }
  // heading, offsets, loops inline; ids made unique per figure.
  EXPECT_EQ(Count(h, "<svg"), 3u);
  EXPECT_EQ(Count(h, "<?xml"), 0u);
  EXPECT_NE(h.find("id='fig_heading_gpPt0'"), std::string::npos);
  EXPECT_NE(h.find("id='fig_offsets_gpPt0'"), std::string::npos);
}

// The chromium command line of a headless run on a closed network.
std::string Chromium(const std::string& user_dir) {
  return "chromium --headless --no-sandbox --disable-gpu --disable-quic "
         "--no-first-run --disable-background-networking "
         "--disable-component-update --disable-sync --user-data-dir=" +
         user_dir;
}

struct PdfInfo {
  std::size_t bytes = 0;
  int pages = 0;
  bool all_a4 = true;
};

PdfInfo ReadPdf(const std::string& path) {
  const std::string pdf = Slurp(path);
  PdfInfo info;
  info.bytes = pdf.size();
  // Each page's "/MediaBox [0 0 W H]" (std::regex would recurse too deep
  // over a whole PDF).
  const std::string key = "/MediaBox [0 0 ";
  for (std::size_t at = pdf.find(key); at != std::string::npos;
       at = pdf.find(key, at + key.size())) {
    ++info.pages;
    std::istringstream box(pdf.substr(at + key.size(), 40));
    double w = 0.0, h = 0.0;
    box >> w >> h;
    // A4 = 210 x 297 mm = 595.28 x 841.89 pt.
    info.all_a4 &= std::abs(w - 595.28) < 1.0 && std::abs(h - 841.89) < 1.0;
  }
  return info;
}

TEST_F(ReportHtml, RendersInHeadlessChromiumOnA4WithThePlots) {
  if (Shell("command -v chromium >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "chromium not installed (scripts/test.sh installs it on "
                    "Debian): the browser rendering of report.html is not "
                    "checked";
  }
  if (!GnuplotDrew()) GTEST_SKIP() << "gnuplot not installed: no figures";
  const std::string out = *dir_ + "/out";
  const std::string quiet = " >" + *dir_ + "/chromium.log 2>&1";
  // Printed to PDF: A4 pages, several of them.
  ASSERT_EQ(Shell(Chromium(*dir_ + "/ud1") + " --no-pdf-header-footer "
                "--print-to-pdf=" + *dir_ + "/report.pdf file://" + out +
                "/report.html" + quiet),
            0)
      << Slurp(*dir_ + "/chromium.log");
  const PdfInfo with_plots = ReadPdf(*dir_ + "/report.pdf");
  EXPECT_GE(with_plots.pages, 2);
  EXPECT_TRUE(with_plots.all_a4);
  // The plots are in the rendering: the same page without its SVGs prints
  // to a much smaller PDF (each figure is hundreds of vector paths).
  std::string bare = *html_;
  for (std::size_t a = bare.find("<svg"); a != std::string::npos;
       a = bare.find("<svg", a)) {
    const std::size_t b = bare.find("</svg>", a);
    ASSERT_NE(b, std::string::npos);
    bare.erase(a, b + 6 - a);
  }
  std::ofstream(out + "/bare.html") << bare;
  ASSERT_EQ(Shell(Chromium(*dir_ + "/ud2") + " --no-pdf-header-footer "
                "--print-to-pdf=" + *dir_ + "/bare.pdf file://" + out +
                "/bare.html" + quiet),
            0);
  const PdfInfo without = ReadPdf(*dir_ + "/bare.pdf");
  EXPECT_GT(with_plots.bytes, without.bytes + 3 * 20000)
      << "with plots " << with_plots.bytes << " bytes, without "
      << without.bytes;
  // A screenshot of the expected size (PNG IHDR width and height).
  ASSERT_EQ(Shell(Chromium(*dir_ + "/ud3") + " --window-size=1000,1400 "
                "--screenshot=" + *dir_ + "/shot.png file://" + out +
                "/report.html" + quiet),
            0);
  const std::string png = Slurp(*dir_ + "/shot.png");
  ASSERT_GT(png.size(), 24u);
  auto be32 = [&](std::size_t at) {
    return (std::uint32_t(std::uint8_t(png[at])) << 24) |
           (std::uint32_t(std::uint8_t(png[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(png[at + 2])) << 8) |
           std::uint32_t(std::uint8_t(png[at + 3]));
  };
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_EQ(be32(16), 1000u);
  EXPECT_EQ(be32(20), 1400u);
  // Not a blank page: text and tables compress far worse than white.
  EXPECT_GT(png.size(), 50000u);
}

}  // namespace
}  // namespace azt
