// azt process --out (issue 6, "Reports"): report.txt, result.json and the
// covariance export for network adjustment on a simulated campaign; the
// files parse back and agree with result.json; --units; nothing is written
// when the exit status is not 0.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "estimator/report/network_export.h"
#include "io/sha256.h"
#include "models/angle.h"
#include "tests/test_util.h"
#include "tests/xml_reader.h"

namespace azt {
namespace {

namespace fs = std::filesystem;

int RunAzt(const std::string& args) {
  const std::string cmd = std::string(AZT_BINARY) + " " + args;
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Hz reading from TS2 to its reference point (gon).
constexpr double kHzToP7Gon = 321.09876;

// The level turning table, 2 sets (TS known, TS2 estimated), simulated
// once; the campaign gets a reference for TS2.
class ProcessExport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // test::TempDir() needs a running test; the suite's folder is made here.
    const char* tmp = std::getenv("TMPDIR");
    dir_ = new std::string(std::string(tmp ? tmp : "/tmp") +
                           "/azt_test_ProcessExport_" +
                           std::to_string(::getpid()));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    const std::string scenario = std::string(AZT_SOURCE_DIR) +
                                 "/examples/scenarios/turning_table_level.yaml";
    ASSERT_EQ(RunAzt("simulate " + scenario + " --out " + *dir_ +
                     "/sim --sets 2 --seed 3 >/dev/null"),
              0);
    YAML::Node c = YAML::LoadFile(*dir_ + "/sim/campaign.yaml");
    YAML::Node ref;
    ref["target"] = "P7";
    ref["hz_gon"] = kHzToP7Gon;
    c["stations"]["TS2"]["reference"] = ref;
    std::ofstream(*dir_ + "/sim/campaign_ref.yaml") << YAML::Dump(c) << "\n";
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string* dir_;
};
std::string* ProcessExport::dir_ = nullptr;

TEST_F(ProcessExport, BatchWritesReportResultAndExports) {
  const std::string out = *dir_ + "/out";
  ASSERT_EQ(RunAzt("process " + *dir_ +
                   "/sim/campaign_ref.yaml --method batch"
                   " --out " +
                   out + " >/dev/null"),
            0);
  for (const char* f : {"report.txt", "result.json", "covariance.csv",
                        "covariance.json", "gama-local.xml",
                        "jag3d-directions.txt", "heading.dat", "offsets.dat"}) {
    EXPECT_TRUE(fs::is_regular_file(out + "/" + f)) << f;
  }
  EXPECT_FALSE(fs::exists(out + "/process.txt"));
  const std::string report = Slurp(out + "/report.txt");
  EXPECT_NE(report.find("global test"), std::string::npos);
  EXPECT_NE(report.find("network adjustment export"), std::string::npos);
  EXPECT_NE(report.find("TS2->P7"), std::string::npos) << report;

  const nlohmann::json j = nlohmann::json::parse(Slurp(out + "/result.json"));
  ASSERT_EQ(j["method"], "batch");
  // The CSV read back: the values of result.json, the matrix of its docs/results.md
  // covariance block (mgon^2), symmetric positive definite.
  const NetworkExport csv =
      ParseCovarianceCsv(Slurp(out + "/covariance.csv"), "covariance.csv");
  const std::size_t n = csv.parameters.size();
  ASSERT_EQ(n, 1u + j["transfers"].size());  // o_TS2 and the transfers
  std::map<std::string, std::size_t> spec;   // docs/results.md covariance index
  for (std::size_t i = 0; i < j["covariance"]["parameters"].size(); ++i)
    spec[j["covariance"]["parameters"][i].get<std::string>()] = i;
  std::vector<std::size_t> at;
  for (std::size_t i = 0; i < n; ++i) {
    const ExportParameter& p = csv.parameters[i];
    if (p.kind == ExportParameter::Kind::kStation) {
      EXPECT_EQ(p.station, "TS2");
      EXPECT_NEAR(RadToGon(p.value_rad),
                  j["stations"]["TS2"]["orientation_gon"].get<double>(),
                  test::kExportValueTolGon);
      at.push_back(spec.at(p.name));
    } else {
      const nlohmann::json& t = j["transfers"][i - 1];
      EXPECT_EQ(p.name, t["set"].get<std::string>() + ":" +
                            t["from"].get<std::string>() + "->" +
                            t["to"].get<std::string>());
      EXPECT_NEAR(RadToGon(p.value_rad),
                  t["orientation_offset_gon"].get<double>(),
                  test::kExportValueTolGon);
      at.push_back(spec.at("transfer " + p.name));
    }
  }
  const double mgon2 = std::pow(MgonToRad(1.0), 2);
  const Eigen::MatrixXd& m = csv.covariance_rad2;
  const double scale = m.cwiseAbs().maxCoeff();
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) {
      EXPECT_NEAR(m(a, b) / mgon2,
                  j["covariance"]["matrix"][at[a]][at[b]].get<double>(),
                  test::kExportMatrixRelTol * scale / mgon2);
      EXPECT_NEAR(m(a, b), m(b, a), test::kExportMatrixRelTol * scale);
    }
  }
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(m).info(), Eigen::Success);

  // Gama: the azimuth TS2 -> P7 = o_TS2 + Hz, its variance in cc^2.
  const test::GamaRead g = test::ReadGama(Slurp(out + "/gama-local.xml"));
  ASSERT_EQ(g.val_gon.size(), 1u);
  EXPECT_EQ(g.from[0], "TS2");
  EXPECT_EQ(g.to[0], "P7");
  EXPECT_NEAR(
      g.val_gon[0],
      WrapGon0To400(j["stations"]["TS2"]["orientation_gon"].get<double>() +
                    kHzToP7Gon),
      test::kExportValueTolGon);
  const double sigma_mgon = j["stations"]["TS2"]["sigma_mgon"].get<double>();
  EXPECT_NEAR(g.cov_cc2(0, 0), 100.0 * sigma_mgon * sigma_mgon,
              1e-9 * g.cov_cc2(0, 0));
  EXPECT_GT(g.cov_cc2(0, 0), 0.0);

  // The JSON export equals the CSV.
  const nlohmann::json cj =
      nlohmann::json::parse(Slurp(out + "/covariance.json"));
  ASSERT_EQ(cj["matrix"].size(), n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      EXPECT_NEAR(cj["matrix"][a][b].get<double>(), m(a, b) / mgon2,
                  test::kExportMatrixRelTol * scale / mgon2);

  // xmllint, where installed (scripts/install-deps.sh has libxml2-utils),
  // agrees that the XML is well-formed.
  if (std::system("command -v xmllint >/dev/null 2>&1") == 0) {
    EXPECT_EQ(
        std::system(("xmllint --noout " + out + "/gama-local.xml").c_str()), 0);
  }
}

// The report starts with its header: version, UTC time, the command line,
// the campaign and every input file with its size and SHA-256 (the same
// digests in result.json's "run").
TEST_F(ProcessExport, ReportHeaderNamesEveryInputWithItsDigest) {
  const std::string out = *dir_ + "/out_header";
  ASSERT_EQ(RunAzt("process " + *dir_ + "/sim/campaign.yaml --method batch"
                   " --out " + out + " >/dev/null 2>&1"),
            0);
  const std::string report = Slurp(out + "/report.txt");
  EXPECT_EQ(report.rfind("azt 0.1.0 - IMU-based azimuth transfer\n", 0), 0u)
      << report.substr(0, 200);
  EXPECT_NE(report.find("command:  azt process "), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(Slurp(out + "/result.json"));
  const nlohmann::json& inputs = j["run"]["inputs"];
  // campaign, 2 IMU logs, 2 TPS files
  ASSERT_EQ(inputs.size(), 5u);
  EXPECT_EQ(inputs[0]["path"], *dir_ + "/sim/campaign.yaml");
  for (const nlohmann::json& in : inputs) {
    const std::string path = in["path"];
    EXPECT_EQ(in["size_bytes"].get<std::uintmax_t>(), fs::file_size(path));
    EXPECT_EQ(in["sha256"].get<std::string>(), Sha256Hex(Slurp(path)));
    EXPECT_NE(report.find(path + "  " + std::to_string(fs::file_size(path)) +
                          " bytes  " + in["sha256"].get<std::string>()),
              std::string::npos)
        << path;
  }
  EXPECT_EQ(j["run"]["utc_time"].get<std::string>().size(), 20u);
  EXPECT_EQ(j["status"]["code"], "ok");
}

// --out owns its folder: an euler1d run into a batch run's folder leaves no
// batch export files, and files of other names stay.
TEST_F(ProcessExport, EulerRunIntoBatchFolderLeavesNoBatchExports) {
  const std::string out = *dir_ + "/out_reuse";
  ASSERT_EQ(RunAzt("process " + *dir_ + "/sim/campaign_ref.yaml --method "
                   "batch --out " + out + " >/dev/null 2>&1"),
            0);
  ASSERT_TRUE(fs::is_regular_file(out + "/covariance.csv"));
  ASSERT_TRUE(fs::is_regular_file(out + "/gama-local.xml"));
  std::ofstream(out + "/notes.txt") << "the surveyor's own file\n";
  ASSERT_EQ(RunAzt("process " + *dir_ + "/sim/campaign_ref.yaml --method "
                   "euler1d --out " + out + " >/dev/null 2>&1"),
            0);
  for (const char* f : {"covariance.csv", "covariance.json", "gama-local.xml",
                        "jag3d-directions.txt"}) {
    EXPECT_FALSE(fs::exists(out + "/" + f)) << f;
  }
  EXPECT_TRUE(fs::is_regular_file(out + "/report.txt"));
  EXPECT_TRUE(fs::is_regular_file(out + "/heading.dat"));
  EXPECT_TRUE(fs::is_regular_file(out + "/notes.txt"));
  const nlohmann::json j = nlohmann::json::parse(Slurp(out + "/result.json"));
  EXPECT_EQ(j["method"], "euler1d");
}

TEST_F(ProcessExport, UnitsDegInReportAndPlotsJsonStaysInGon) {
  const std::string out = *dir_ + "/deg";
  ASSERT_EQ(RunAzt("process " + *dir_ +
                   "/sim/campaign_ref.yaml --method euler1d"
                   " --units deg --out " +
                   out + " >/dev/null"),
            0);
  const std::string report = Slurp(out + "/report.txt");
  EXPECT_NE(report.find(" deg  sigma "), std::string::npos) << report;
  EXPECT_NE(report.find(" arcsec"), std::string::npos);
  EXPECT_EQ(report.find(" mgon"), std::string::npos) << report;
  EXPECT_NE(Slurp(out + "/heading.gp").find("since the start (deg)"),
            std::string::npos);
  const std::string offsets = Slurp(out + "/offsets.dat");
  EXPECT_NE(offsets.find("residual_arcsec sigma_arcsec"), std::string::npos);
  EXPECT_EQ(offsets.find("mgon"), std::string::npos) << offsets;
  const nlohmann::json j = nlohmann::json::parse(Slurp(out + "/result.json"));
  EXPECT_TRUE(j["stations"]["TS2"].contains("orientation_gon"));
  EXPECT_TRUE(j["transfers"][0].contains("orientation_offset_gon"));
  // The Euler methods have no covariance: no export files.
  EXPECT_FALSE(fs::exists(out + "/covariance.csv"));
  EXPECT_NE(report.find("needs --method batch"), std::string::npos);
}

TEST_F(ProcessExport, UsageErrorsExit2AndWriteNothing) {
  const std::string c = *dir_ + "/sim/campaign_ref.yaml";
  const std::string out = *dir_ + "/usage";
  EXPECT_EQ(
      RunAzt("process " + c + " --units rad --out " + out + " 2>/dev/null"), 2);
  EXPECT_EQ(
      RunAzt("process " + c + " --export xml --out " + out + " 2>/dev/null"),
      2);
  EXPECT_EQ(RunAzt("process " + c + " --method euler1d --export csv --out " +
                   out + " >/dev/null 2>&1"),
            2);
  EXPECT_EQ(RunAzt("process " + c + " --export csv 2>/dev/null"), 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(ProcessExport, NamedGamaWithoutReferenceIsBadInput) {
  const std::string out = *dir_ + "/noref";
  EXPECT_EQ(RunAzt("process " + *dir_ +
                   "/sim/campaign.yaml --method batch"
                   " --export gama --out " +
                   out + " --json " + *dir_ + "/noref.json >/dev/null 2>&1"),
            1);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(*dir_ + "/noref.json"));
  // By default the formats the campaign cannot give are skipped.
  ASSERT_EQ(RunAzt("process " + *dir_ +
                   "/sim/campaign.yaml --method batch"
                   " --out " +
                   out + " >/dev/null"),
            0);
  EXPECT_TRUE(fs::exists(out + "/covariance.csv"));
  EXPECT_FALSE(fs::exists(out + "/gama-local.xml"));
  EXPECT_NE(Slurp(out + "/report.txt").find("no 'reference'"),
            std::string::npos);
}

TEST_F(ProcessExport, FailedSetWritesNoFile) {
  // A reading moved into the turn of set01 (outside every static period).
  const std::string sim = *dir_ + "/sim";
  const std::string bad = *dir_ + "/bad";
  fs::create_directories(bad);
  for (const auto& e : fs::directory_iterator(sim))
    fs::copy_file(e.path(), bad + "/" + e.path().filename().string(),
                  fs::copy_options::overwrite_existing);
  std::ifstream in(bad + "/set01_tps.txt");
  std::stringstream text;
  std::string line;
  bool moved = false;
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string station, t;
    if (!moved && line[0] != '#' && (f >> station >> t)) {
      text << station << " 140.0" << line.substr(line.find(t) + t.size())
           << "\n";
      moved = true;
    } else {
      text << line << "\n";
    }
  }
  in.close();
  ASSERT_TRUE(moved);
  std::ofstream(bad + "/set01_tps.txt") << text.str();
  const std::string out = *dir_ + "/bad_out";
  EXPECT_EQ(RunAzt("process " + bad + "/campaign.yaml --method euler1d --out " +
                   out + " --json " + *dir_ + "/bad.json >/dev/null 2>&1"),
            1);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(*dir_ + "/bad.json"));
}

// A weighted datum (TS, 1 mgon; issue 15): never exported; by default the
// station covariance is conditional on it, --export_datum_sigma adds the
// datum's variance; the headers and the report say which.
TEST_F(ProcessExport, WeightedDatumConditionalOrIncluded) {
  YAML::Node c = YAML::LoadFile(*dir_ + "/sim/campaign_ref.yaml");
  c["stations"]["TS"]["sigma_mgon"] = 1.0;
  const std::string campaign = *dir_ + "/sim/campaign_weighted.yaml";
  std::ofstream(campaign) << YAML::Dump(c) << "\n";
  double variance_mgon2[2] = {0.0, 0.0};
  for (int include = 0; include < 2; ++include) {
    const std::string out = *dir_ + "/weighted" + std::to_string(include);
    ASSERT_EQ(RunAzt("process " + campaign + " --method batch --out " + out +
                     (include ? " --export_datum_sigma" : "") + " >/dev/null"),
              0);
    const std::string text = Slurp(out + "/covariance.csv");
    EXPECT_NE(text.find("TS 251.234560000 gon sigma 1.0000 mgon"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find(include ? "INCLUDES the datum's sigma"
                                : "CONDITIONAL ON THE DATUM"),
              std::string::npos);
    EXPECT_NE(Slurp(out + "/report.txt").find("frame: none declared"),
              std::string::npos);
    const NetworkExport ex = ParseCovarianceCsv(text, "covariance.csv");
    bool ts2 = false;
    for (const ExportParameter& p : ex.parameters) {
      EXPECT_NE(p.station, "TS");
      if (p.station != "TS2") continue;
      ts2 = true;
      variance_mgon2[include] = RadToMgon(p.sigma_rad) * RadToMgon(p.sigma_rad);
    }
    EXPECT_TRUE(ts2);
  }
  const double added = variance_mgon2[1] - variance_mgon2[0];
  EXPECT_GT(added, 0.9);
  EXPECT_LT(added, 1.0 + 1e-3);
}

}  // namespace
}  // namespace azt
