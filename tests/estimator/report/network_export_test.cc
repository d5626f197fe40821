// Covariance export for network adjustment (issue 6): every file parses
// back, the matrix read back is symmetric positive definite and equals the
// adjustment's covariance to the printed precision, and the values equal
// those of result.json.
#include "estimator/report/network_export.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "estimator/report/batch_report.h"
#include "estimator/report/process_report.h"
#include "io/errors.h"
#include "models/angle.h"
#include "tests/estimator/batch_synthetic.h"
#include "tests/test_util.h"
#include "tests/xml_reader.h"

namespace azt {
namespace {

void ExpectSpd(const Eigen::MatrixXd& m, const char* what) {
  ASSERT_GT(m.rows(), 0) << what;
  EXPECT_LE((m - m.transpose()).cwiseAbs().maxCoeff(),
            test::kExportMatrixRelTol * m.cwiseAbs().maxCoeff())
      << what << " is not symmetric";
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0)
      << what << " is not positive definite";
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(m).info(), Eigen::Success) << what;
}

void ExpectMatrixNear(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                      const char* what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  const double scale = b.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      EXPECT_NEAR(a(i, j), b(i, j), test::kExportMatrixRelTol * scale)
          << what << " (" << i << ", " << j << ")";
}

// One adjustment for all tests of the suite: two synthetic shaft sets
// TOP -> BOTTOM -> TOP2 (TOP fixed; BOTTOM and TOP2 estimated: two
// correlated station orientations and four transfers).
class NetworkExportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    test::SyntheticConfig c;
    c.seed = 7;
    c.back_to_top = true;
    data_ = new CampaignData(test::MakeSyntheticCampaign(c, 2));
    result_ = new batch::BatchResult(RunBatch(*data_, batch::BatchOptions()));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete data_;
  }
  static std::vector<StationSpec> References() {
    const auto station = [](const char* name, std::optional<double> o_gon,
                            const char* target, double hz_gon) {
      StationSpec s;
      s.name = name;
      s.orientation_gon = o_gon;
      s.reference = StationReference{target, hz_gon, 0.0, 0};
      return s;
    };
    return {station("TOP", 12.34567, "P1", 10.0),
            station("BOTTOM", std::nullopt, "P12", 123.4567),
            station("TOP2", std::nullopt, "P1", 390.0)};
  }
  static CampaignData* data_;
  static batch::BatchResult* result_;
};
CampaignData* NetworkExportTest::data_ = nullptr;
batch::BatchResult* NetworkExportTest::result_ = nullptr;

TEST_F(NetworkExportTest, HoldsTheAdjustmentsCovariance) {
  const batch::BatchResult& r = *result_;
  const NetworkExport ex = BuildNetworkExport(r, "synthetic");
  ASSERT_EQ(ex.parameters.size(), 2u + r.transfers.size());
  ASSERT_EQ(r.transfers.size(), 4u);
  EXPECT_EQ(ex.parameters[0].name, "o_BOTTOM");
  EXPECT_EQ(ex.parameters[1].name, "o_TOP2");
  // Stations: the joint covariance, element by element.
  std::map<std::string, int> joint;
  for (std::size_t i = 0; i < r.covariance.parameters.size(); ++i)
    joint[r.covariance.parameters[i]] = static_cast<int>(i);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      EXPECT_EQ(ex.covariance_rad2(a, b),
                r.covariance.matrix(joint.at(ex.parameters[a].name),
                                    joint.at(ex.parameters[b].name)));
  // The two unknown stations are correlated through the shared calibration
  // and biases: the full matrix matters.
  EXPECT_GT(std::abs(ex.covariance_rad2(0, 1)), 0.1 * ex.covariance_rad2(0, 0));
  // Transfers: the per-ride covariance; no cross terms to the stations.
  EXPECT_EQ(ex.covariance_rad2.bottomRightCorner(4, 4),
            r.transfer_covariance.matrix);
  EXPECT_EQ(ex.covariance_rad2.topRightCorner(2, 4).norm(), 0.0);
  for (std::size_t i = 0; i < ex.parameters.size(); ++i) {
    EXPECT_NEAR(std::sqrt(ex.covariance_rad2(i, i)), ex.parameters[i].sigma_rad,
                1e-15);
  }
  ExpectSpd(ex.covariance_rad2, "the exported covariance");
}

TEST_F(NetworkExportTest, CsvRoundTripEqualsResultJson) {
  const NetworkExport ex = BuildNetworkExport(*result_, "synthetic");
  const std::string csv = CovarianceCsv(ex);
  const NetworkExport back = ParseCovarianceCsv(csv, "covariance.csv");
  ASSERT_EQ(back.parameters.size(), ex.parameters.size());
  ExpectSpd(back.covariance_rad2, "the CSV matrix");
  ExpectMatrixNear(back.covariance_rad2, ex.covariance_rad2, "CSV matrix");
  // The values equal those of result.json (the docs/results.md keys).
  const ProcessResult p = batch::BatchToProcessResult(*data_, *result_);
  nlohmann::json j = ProcessResultToJson(p);
  for (std::size_t i = 0; i < back.parameters.size(); ++i) {
    const ExportParameter& b = back.parameters[i];
    EXPECT_EQ(b.name, ex.parameters[i].name);
    EXPECT_EQ(b.kind, ex.parameters[i].kind);
    if (b.kind == ExportParameter::Kind::kStation) {
      EXPECT_NEAR(RadToGon(b.value_rad),
                  j["stations"][b.station]["orientation_gon"].get<double>(),
                  test::kExportValueTolGon);
      EXPECT_NEAR(RadToMgon(b.sigma_rad),
                  j["stations"][b.station]["sigma_mgon"].get<double>(), 1e-6);
    } else {
      const nlohmann::json& t = j["transfers"][i - 2];
      EXPECT_EQ(b.set, t["set"]);
      EXPECT_EQ(b.from, t["from"]);
      EXPECT_EQ(b.to, t["to"]);
      EXPECT_NEAR(RadToGon(b.value_rad),
                  t["orientation_offset_gon"].get<double>(),
                  test::kExportValueTolGon);
      EXPECT_NEAR(RadToMgon(b.sigma_rad), t["sigma_mgon"].get<double>(), 1e-6);
    }
  }
}

TEST_F(NetworkExportTest, JsonMatrixInMgon2) {
  const NetworkExport ex = BuildNetworkExport(*result_, "synthetic");
  const nlohmann::json j =
      nlohmann::json::parse(CovarianceJson(ex).dump(2));  // as written
  const std::size_t n = ex.parameters.size();
  ASSERT_EQ(j["parameters"].size(), n);
  ASSERT_EQ(j["units"].size(), n);
  ASSERT_EQ(j["matrix"].size(), n);
  Eigen::MatrixXd m(n, n);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      m(a, b) =
          MgonToRad(1.0) * MgonToRad(1.0) * j["matrix"][a][b].get<double>();
  ExpectSpd(m, "the JSON matrix");
  ExpectMatrixNear(m, ex.covariance_rad2, "JSON matrix");
  EXPECT_EQ(j["entries"][0]["station"], "BOTTOM");
  EXPECT_NEAR(j["entries"][0]["value_gon"].get<double>(),
              RadToGon(ex.parameters[0].value_rad), 1e-12);
  EXPECT_EQ(j["entries"][2]["kind"], "transfer");
}

TEST_F(NetworkExportTest, GamaAzimuthsAreOrientationPlusHz) {
  const NetworkExport ex = BuildNetworkExport(*result_, "synthetic");
  const AzimuthExport az = BuildAzimuthExport(ex, References());
  ASSERT_EQ(az.azimuths.size(), 2u);
  // TOP is the fixed datum: not an azt result, left out with a note.
  ASSERT_EQ(az.notes.size(), 1u);
  EXPECT_NE(az.notes[0].find("TOP"), std::string::npos);
  EXPECT_NE(az.notes[0].find("fixed datum"), std::string::npos);
  const test::GamaRead g = test::ReadGama(GamaLocalXml(az, "test & <check>"));
  ASSERT_EQ(g.val_gon.size(), 2u);
  EXPECT_EQ(g.from[0], "BOTTOM");
  EXPECT_EQ(g.to[0], "P12");
  EXPECT_EQ(g.from[1], "TOP2");
  const double o_bottom_gon = RadToGon(ex.parameters[0].value_rad);
  const double o_top2_gon = RadToGon(ex.parameters[1].value_rad);
  EXPECT_NEAR(g.val_gon[0], WrapGon0To400(o_bottom_gon + 123.4567),
              test::kExportValueTolGon);
  // TOP2 is ~12.35 gon: + 390 gon wraps past 400.
  EXPECT_GT(o_top2_gon + 390.0, 400.0);
  EXPECT_NEAR(g.val_gon[1], WrapGon0To400(o_top2_gon + 390.0),
              test::kExportValueTolGon);
  EXPECT_LT(g.val_gon[1], 400.0);
  // cc^2 = (0.1 mgon)^2: 100 x the mgon^2 of the adjustment.
  const double cc2_per_rad2 = std::pow(RadToMgon(1.0) * 10.0, 2);
  ExpectSpd(g.cov_cc2, "the Gama cov-mat");
  ExpectMatrixNear(g.cov_cc2 / cc2_per_rad2,
                   ex.covariance_rad2.topLeftCorner(2, 2), "Gama cov-mat");
}

TEST_F(NetworkExportTest, ReferenceSigmaAddsToTheDiagonalOnly) {
  const NetworkExport ex = BuildNetworkExport(*result_, "synthetic");
  std::vector<StationSpec> st = References();
  st[1].reference->sigma_mgon = 0.3;
  const AzimuthExport az = BuildAzimuthExport(ex, st);
  ASSERT_EQ(az.azimuths.size(), 2u);
  EXPECT_NEAR(az.covariance_rad2(0, 0),
              ex.covariance_rad2(0, 0) + std::pow(MgonToRad(0.3), 2), 1e-20);
  EXPECT_EQ(az.covariance_rad2(0, 1), ex.covariance_rad2(0, 1));
  EXPECT_EQ(az.covariance_rad2(1, 1), ex.covariance_rad2(1, 1));
  EXPECT_NEAR(az.azimuths[0].sigma_rad, std::sqrt(az.covariance_rad2(0, 0)),
              1e-18);
}

TEST_F(NetworkExportTest, Jag3dLinesAreStationTargetValueSigma) {
  const NetworkExport ex = BuildNetworkExport(*result_, "synthetic");
  // One azimuth (BOTTOM only): no correlations to lose.
  std::vector<StationSpec> refs = References();
  refs.pop_back();
  const AzimuthExport az = BuildAzimuthExport(ex, refs);
  ASSERT_EQ(az.azimuths.size(), 1u);
  const std::string text = Jag3dDirections(az, "synthetic");
  EXPECT_NE(text.find("# the flat format carries no correlations"),
            std::string::npos);
  std::istringstream in(text);
  std::string line;
  std::size_t k = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream f(line);
    std::string from, to, extra;
    double value = 0.0, sigma = 0.0;
    ASSERT_TRUE(static_cast<bool>(f >> from >> to >> value >> sigma)) << line;
    EXPECT_FALSE(static_cast<bool>(f >> extra)) << line;
    ASSERT_LT(k, az.azimuths.size());
    EXPECT_EQ(from, az.azimuths[k].from);
    EXPECT_EQ(to, az.azimuths[k].to);
    EXPECT_NEAR(value, RadToGon(az.azimuths[k].azimuth_rad),
                test::kExportValueTolGon);
    EXPECT_NEAR(GonToRad(sigma), az.azimuths[k].sigma_rad, GonToRad(1e-9));
    // JAG3D reads the 4th column as a sigma only when it is < 1.
    EXPECT_LT(sigma, 1.0);
    ++k;
  }
  EXPECT_EQ(k, 1u);
}

TEST_F(NetworkExportTest, Jag3dRefusesCorrelatedAzimuths) {
  const NetworkExport ex = BuildNetworkExport(*result_, "synthetic");
  const AzimuthExport az = BuildAzimuthExport(ex, References());
  ASSERT_EQ(az.azimuths.size(), 2u);
  int line = -1;
  const std::string why = Jag3dRefusal(az, &line);
  EXPECT_NE(why.find("are correlated"), std::string::npos) << why;
  EXPECT_NE(why.find("gama-local.xml"), std::string::npos) << why;
  EXPECT_THROW(Jag3dDirections(az, "synthetic"), InputError);
  // Uncorrelated (the off-diagonal removed): written.
  AzimuthExport diag = az;
  diag.covariance_rad2(0, 1) = diag.covariance_rad2(1, 0) = 0.0;
  EXPECT_EQ(Jag3dRefusal(diag, &line), "");
  EXPECT_NO_THROW(Jag3dDirections(diag, "synthetic"));
}

TEST_F(NetworkExportTest, Jag3dRefusesNamesWithBlanks) {
  const NetworkExport ex = BuildNetworkExport(*result_, "synthetic");
  std::vector<StationSpec> refs = References();
  refs.pop_back();
  refs[1].reference->target = "P 12";
  refs[1].yaml_line = 17;
  const AzimuthExport az = BuildAzimuthExport(ex, refs);
  ASSERT_EQ(az.azimuths.size(), 1u);
  int line = 0;
  const std::string why = Jag3dRefusal(az, &line);
  EXPECT_NE(why.find("'P 12' has a blank"), std::string::npos) << why;
  EXPECT_EQ(line, 17);
  try {
    Jag3dDirections(az, "campaign.yaml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("campaign.yaml:17"),
              std::string::npos)
        << e.what();
  }
}

TEST(NetworkExport, WithoutReferencesOnlyNotes) {
  batch::BatchResult r;
  batch::StationEstimate a;
  a.name = "A";
  a.estimated = true;
  a.orientation_rad = GonToRad(399.9999999);
  a.sigma_rad = MgonToRad(0.5);
  r.stations = {a};
  r.covariance.parameters = {"delta", "o_A"};
  r.covariance.units = {"rad", "rad"};
  r.covariance.matrix =
      Eigen::Matrix2d::Identity() * std::pow(MgonToRad(0.5), 2);
  r.transfer_covariance.matrix.resize(0, 0);
  const NetworkExport ex = BuildNetworkExport(r, "c");
  ASSERT_EQ(ex.parameters.size(), 1u);
  StationSpec spec_a;
  spec_a.name = "A";
  const AzimuthExport az = BuildAzimuthExport(ex, {spec_a});
  EXPECT_TRUE(az.azimuths.empty());
  ASSERT_EQ(az.notes.size(), 1u);
  EXPECT_NE(az.notes[0].find("no 'reference'"), std::string::npos);
  // The CSV still holds the orientation, near the 400 gon wrap.
  const NetworkExport back = ParseCovarianceCsv(CovarianceCsv(ex), "c.csv");
  EXPECT_NEAR(RadToGon(back.parameters[0].value_rad), 399.9999999,
              test::kExportValueTolGon);
}

TEST(NetworkExport, NamesWithCommasQuotesAndXmlCharacters) {
  NetworkExport ex;
  ex.campaign = "c";
  ExportParameter p;
  p.name = "o_A,\"1\"";
  p.station = "A,\"1\"";
  p.value_rad = GonToRad(1.0);
  p.sigma_rad = MgonToRad(1.0);
  ex.parameters = {p};
  ex.covariance_rad2 =
      Eigen::MatrixXd::Constant(1, 1, std::pow(MgonToRad(1.0), 2));
  const NetworkExport back = ParseCovarianceCsv(CovarianceCsv(ex), "c.csv");
  EXPECT_EQ(back.parameters[0].name, p.name);
  EXPECT_EQ(back.parameters[0].station, p.station);
  StationSpec s;
  s.name = "A,\"1\"";
  s.reference = StationReference{"P&1", 0.0, 0.0, 0};
  const AzimuthExport az = BuildAzimuthExport(ex, {s});
  const test::GamaRead g = test::ReadGama(GamaLocalXml(az, "a < b"));
  ASSERT_EQ(g.from.size(), 1u);
  EXPECT_EQ(g.from[0], "A,\"1\"");
  EXPECT_EQ(g.to[0], "P&1");
  EXPECT_NEAR(g.cov_cc2(0, 0), 100.0, 1e-9);  // 1 mgon^2 = 100 cc^2
}

TEST(NetworkExport, BadCsvNamesTheLine) {
  NetworkExport ex;
  ExportParameter p;
  p.name = "o_A";
  p.station = "A";
  ex.parameters = {p};
  ex.covariance_rad2 =
      Eigen::MatrixXd::Constant(1, 1, std::pow(MgonToRad(1.0), 2));
  const std::string good = CovarianceCsv(ex);
  struct Case {
    std::string from, to;
    const char* says;
  };
  const Case cases[] = {
      {"A,,,,", "A,,,", "9 fields expected"},
      {"station,A", "stations,A", "kind 'station' or 'transfer' expected"},
      {"covariance_mgon2,o_A", "covariance_mgon2,o_B", "name 'o_A' expected"},
      {"o_A,1\n", "o_A,abc\n", "a finite number expected, got 'abc'"},
  };
  for (const Case& c : cases) {
    std::string bad = good;
    const std::size_t at = bad.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    bad.replace(at, c.from.size(), c.to);
    try {
      ParseCovarianceCsv(bad, "bad.csv");
      ADD_FAILURE() << "no error for " << c.says;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "bad.csv");
      EXPECT_GT(e.line(), 0);
      EXPECT_NE(e.message().find(c.says), std::string::npos) << e.what();
    }
  }
  // A file cut short.
  EXPECT_THROW(
      ParseCovarianceCsv(good.substr(0, good.rfind("o_A,")), "cut.csv"),
      InputError);
}

// Honest datum (issue 15, item 2). The same two sets with TOP weighted
// (sigma 1 mgon) and with TOP fixed: the weighted datum is not exported,
// the default export is conditional on it and equals the fixed-datum
// adjustment, and --export_datum_sigma gives the joint covariance.
class WeightedDatumTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    test::SyntheticConfig c;
    c.seed = 7;
    c.back_to_top = true;
    CampaignData data = test::MakeSyntheticCampaign(c, 2);
    fixed_ = new batch::BatchResult(RunBatch(data, batch::BatchOptions()));
    data.stations[0].sigma_rad = MgonToRad(1.0);
    weighted_ = new batch::BatchResult(RunBatch(data, batch::BatchOptions()));
    StationSpec top;
    top.name = "TOP";
    top.orientation_gon = c.o_top_gon;
    top.sigma_mgon = 1.0;
    stations_ = new std::vector<StationSpec>{top};
  }
  static void TearDownTestSuite() {
    delete fixed_;
    delete weighted_;
    delete stations_;
  }
  static batch::BatchResult* fixed_;
  static batch::BatchResult* weighted_;
  static std::vector<StationSpec>* stations_;
};
batch::BatchResult* WeightedDatumTest::fixed_ = nullptr;
batch::BatchResult* WeightedDatumTest::weighted_ = nullptr;
std::vector<StationSpec>* WeightedDatumTest::stations_ = nullptr;

TEST_F(WeightedDatumTest, WeightedDatumIsNotExported) {
  ASSERT_TRUE(weighted_->stations[0].estimated);  // TOP: weighted, adjusted
  for (bool include : {false, true}) {
    ExportOptions o;
    o.include_datum_sigma = include;
    o.stations = stations_;
    const NetworkExport ex = BuildNetworkExport(*weighted_, "synthetic", o);
    for (const ExportParameter& p : ex.parameters) EXPECT_NE(p.station, "TOP");
    EXPECT_EQ(ex.parameters[0].name, "o_BOTTOM");
    EXPECT_EQ(ex.parameters[1].name, "o_TOP2");
    ASSERT_EQ(ex.datum.size(), 1u);
    EXPECT_EQ(ex.datum[0].station, "TOP");
    EXPECT_NEAR(RadToMgon(ex.datum[0].sigma_rad), 1.0, 1e-12);
    const std::string csv = CovarianceCsv(ex);
    EXPECT_NE(csv.find("# datum (known stations, not exported as results): "
                       "TOP 12.345670000 gon sigma 1.0000 mgon"),
              std::string::npos)
        << csv;
    EXPECT_NE(csv.find(include ? "INCLUDES the datum's sigma"
                               : "CONDITIONAL ON THE DATUM"),
              std::string::npos)
        << csv;
    const nlohmann::json j = CovarianceJson(ex);
    EXPECT_EQ(j["conditional_on_datum"].get<bool>(), !include);
    EXPECT_EQ(j["datum"][0]["kind"], "weighted");
    EXPECT_EQ(j["sigma"], "a-priori");
  }
}

TEST_F(WeightedDatumTest, ConditionalExportEqualsTheFixedDatumSolution) {
  ExportOptions o;
  o.stations = stations_;
  const NetworkExport cond = BuildNetworkExport(*weighted_, "synthetic", o);
  const NetworkExport fix = BuildNetworkExport(*fixed_, "synthetic");
  EXPECT_NE(CovarianceCsv(fix).find("TOP 12.345670000 gon fixed"),
            std::string::npos);
  for (int a = 0; a < 2; ++a) {
    // Values: the fixed-datum solution within 1 % of sigma (the two
    // adjustments are linearised at slightly different points).
    EXPECT_NEAR(cond.parameters[a].value_rad, fix.parameters[a].value_rad,
                0.01 * fix.parameters[a].sigma_rad)
        << a;
    for (int b = 0; b < 2; ++b) {
      EXPECT_NEAR(cond.covariance_rad2(a, b), fix.covariance_rad2(a, b),
                  1e-3 * fix.covariance_rad2(a, a))
          << a << ", " << b;
    }
  }
}

TEST_F(WeightedDatumTest, IncludedDatumSigmaIsTheJointCovariance) {
  ExportOptions o;
  o.stations = stations_;
  o.include_datum_sigma = true;
  const NetworkExport inc = BuildNetworkExport(*weighted_, "synthetic", o);
  o.include_datum_sigma = false;
  const NetworkExport cond = BuildNetworkExport(*weighted_, "synthetic", o);
  std::map<std::string, int> joint;
  for (std::size_t i = 0; i < weighted_->covariance.parameters.size(); ++i)
    joint[weighted_->covariance.parameters[i]] = static_cast<int>(i);
  for (int a = 0; a < 2; ++a) {
    EXPECT_EQ(inc.parameters[a].sigma_rad,
              weighted_->stations[a + 1].sigma_rad);
    for (int b = 0; b < 2; ++b) {
      EXPECT_EQ(inc.covariance_rad2(a, b),
                weighted_->covariance.matrix(joint.at(inc.parameters[a].name),
                                             joint.at(inc.parameters[b].name)));
    }
    // The datum's 1 mgon adds (almost fully) to each station's variance.
    const double added_mgon2 =
        RadToMgon(1.0) * RadToMgon(1.0) *
        (inc.covariance_rad2(a, a) - cond.covariance_rad2(a, a));
    EXPECT_GT(added_mgon2, 0.9);
    EXPECT_LT(added_mgon2, 1.0 + 1e-6);
  }
  // ... and correlates the stations: the off-diagonal grows by as much.
  EXPECT_GT(RadToMgon(1.0) * RadToMgon(1.0) *
                (inc.covariance_rad2(0, 1) - cond.covariance_rad2(0, 1)),
            0.9);
  ExpectSpd(inc.covariance_rad2.topLeftCorner(2, 2), "with the datum sigma");
  ExpectSpd(cond.covariance_rad2.topLeftCorner(2, 2), "conditional");
}

}  // namespace
}  // namespace azt
