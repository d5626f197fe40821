// Shared test tolerances (named, in physical units, with their reason) and
// helpers. Tests that need ../shared/data skip with a message where absent.
#ifndef AZT_TESTS_TEST_UTIL_H_
#define AZT_TESTS_TEST_UTIL_H_

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include <gtest/gtest.h>

namespace azt {
namespace test {

// Numerical round-off of double-precision rotation algebra.
constexpr double kRotationTolRad = 1e-12;
// Azimuth agreement where only numerics differ, not noise.
constexpr double kAzimuthTolMgon = 0.01;
// Angle conversions are exact up to a few ulps.
constexpr double kAngleTolRad = 1e-14;
// Exported files (estimator/report/network_export.h) print 12 significant digits
// for matrices and 1e-9 gon for values: what a file read back reproduces.
constexpr double kExportMatrixRelTol = 1e-11;
constexpr double kExportValueTolGon = 1e-9;
// GeographicLib normal gravity vs. published WGS84 values (7-8 digits given).
constexpr double kGravityTolMPerS2 = 1e-7;

// The number of runs of a Monte Carlo test: `ci_runs` by default, sized so
// that CI on two cores stays short, or the count in the environment
// variable AZT_MC_RUNS (e.g. AZT_MC_RUNS=500 for the figures measured once
// and reported). Tolerances that depend on the count are derived from it.
inline int MonteCarloRuns(int ci_runs) {
  if (const char* env = std::getenv("AZT_MC_RUNS")) {
    const int n = std::atoi(env);
    if (n > 0) return n;
  }
  return ci_runs;
}

// Folder that holds docs/.md, data/ and paper/ (the ../shared beside the
// checkout, or $AZT_SHARED_DIR).
inline std::string SharedDir() {
  if (const char* env = std::getenv("AZT_SHARED_DIR")) return env;
  return std::string(AZT_SOURCE_DIR) + "/../shared";
}

// Path of a file in shared/data, or "" when absent (then skip).
inline std::string SharedDataFile(const std::string& name) {
  const std::string path = SharedDir() + "/data/" + name;
  std::ifstream f(path);
  return f.good() ? path : std::string();
}

// The scratch folders of this test program, removed when it ends (kept
// for inspection with AZT_KEEP_TEST_DIRS=1).
class ScratchFolders {
 public:
  ~ScratchFolders() {
    if (std::getenv("AZT_KEEP_TEST_DIRS") != nullptr) return;
    for (const std::string& dir : dirs_) {
      std::error_code ignored;
      std::filesystem::remove_all(dir, ignored);
    }
  }
  void Add(const std::string& dir) { dirs_.push_back(dir); }

 private:
  std::vector<std::string> dirs_;
};

inline ScratchFolders& ScratchFoldersOfThisProgram() {
  static ScratchFolders folders;
  return folders;
}

// A scratch folder for this test, under $TMPDIR (else /tmp), named after
// the test and the process; removed when the test program ends.
inline std::string TempDir() {
  const char* t = std::getenv("TMPDIR");
  std::string base = t ? t : "/tmp";
  const testing::TestInfo* info =
      testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "_" + info->name();
  for (char& c : name)
    if (c == '/') c = '_';
  const std::string dir =
      base + "/azt_test_" + name + "_" + std::to_string(::getpid());
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) ADD_FAILURE() << "cannot create " << dir << ": " << error.message();
  ScratchFoldersOfThisProgram().Add(dir);
  return dir;
}

}  // namespace test
}  // namespace azt

#define AZT_SKIP_WITHOUT_SHARED_DATA(path, name)                        \
  const std::string path = ::azt::test::SharedDataFile(name);           \
  if (path.empty()) {                                                   \
    GTEST_SKIP() << "../shared/data/" << name                           \
                 << " is absent (users don't have it); test skipped";   \
  }

#endif  // AZT_TESTS_TEST_UTIL_H_
