// The real client (issue 15, item 6): azt's gama-local.xml export merged
// into small networks and adjusted by GNU Gama's gama-local 2.03 (built
// once per build tree by scripts/build-gama-local.sh, a ctest fixture; the
// path comes in AZT_GAMA_LOCAL). Checked against azt's own numbers:
//   - one azimuth, no redundancy: the adjusted azimuth equals the exported
//     one and its standard deviation is sqrt(cov) within 1 %;
//   - two correlated azimuths to one new point (with a distance, one
//     redundancy): gama-local's covariance of the new point, and the
//     adjusted azimuths' sigmas that follow from it, equal the
//     least-squares prediction from the exported covariance within 1 %,
//     and differ from those of the same file with the off-diagonal
//     removed, which gama-local reproduces as well;
//   - a weighted datum exported with its sigma: gama-local's sigma of the
//     azimuth is azt's joint station sigma within 2 %.
// What gama-local printed (its adjusted observations) goes to the test log.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "estimator/batch/problem.h"
#include "estimator/report/network_export.h"
#include "models/angle.h"
#include "tests/estimator/batch_synthetic.h"
#include "tests/test_util.h"

namespace azt {
namespace {

// gama-local's standard deviations of angles are printed in cc with three
// decimals (1e-4 mgon): relative 1e-4 at the sigmas here, far below 1 %.
constexpr double kSigmaRelTol = 0.01;
constexpr double kCcPerRad = 200.0 / kPi * 1e4;

std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream o;
  o << f.rdbuf();
  return o.str();
}

std::string GamaLocalPath() {
  const char* p = std::getenv("AZT_GAMA_LOCAL");
  if (p == nullptr) return "";
  std::ifstream f(p);
  return f.good() ? std::string(p) : std::string();
}

#define AZT_SKIP_WITHOUT_GAMA(path)                                    \
  const std::string path = GamaLocalPath();                            \
  if (path.empty()) {                                                  \
    GTEST_SKIP() << "gama-local not built (../shared/third_party/"     \
                    "gnu-gama-2.03.tar.gz absent, or the fixture "     \
                    "test third_party.gama_local_build did not run); " \
                    "test skipped";                                    \
  }

struct Point {
  std::string id;
  double north_m = 0.0, east_m = 0.0;
  bool fixed = false;
};

struct AdjustedAzimuth {
  std::string from, to;
  double obs_gon = 0.0, adj_gon = 0.0, stdev_cc = 0.0;
};

struct Adjusted {
  std::vector<AdjustedAzimuth> azimuths;
  // The <coordinates> <cov-mat> of the adjusted points (mm^2), the upper
  // band by rows as gama-local writes it.
  std::vector<double> coordinate_cov_mm2;
};

// The <obs> element of azt's export, to merge into a network.
std::string ObsElement(const std::string& export_xml) {
  const std::size_t b = export_xml.find("<obs");
  const std::size_t e = export_xml.find("</obs>");
  EXPECT_NE(b, std::string::npos);
  EXPECT_NE(e, std::string::npos);
  return export_xml.substr(b, e + 6 - b);
}

std::string Network(const std::vector<Point>& points,
                    const std::string& distance_obs,
                    const std::string& merged_obs) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<gama-local xmlns=\"http://www.gnu.org/software/gama/gama-local\">\n"
    << "<network axes-xy=\"ne\" angles=\"left-handed\">\n"
    << "<description>azt test network</description>\n"
    // sigma-act apriori: standard deviations from the given covariances
    // (m0 = 10 cc is only the unit weight; it cancels).
    << "<parameters sigma-apr=\"10\" conf-pr=\"0.95\" tol-abs=\"1000\" "
       "sigma-act=\"apriori\" />\n"
    << "<points-observations distance-stdev=\"1.0\">\n";
  char buf[200];
  for (const Point& p : points) {
    std::snprintf(buf, sizeof(buf),
                  "<point id=\"%s\" x=\"%.6f\" y=\"%.6f\" %s=\"xy\" />\n",
                  p.id.c_str(), p.north_m, p.east_m, p.fixed ? "fix" : "adj");
    o << buf;
  }
  o << distance_obs << merged_obs << "\n</points-observations>\n"
    << "</network>\n</gama-local>\n";
  return o.str();
}

double Field(const std::string& block, const std::string& tag) {
  const std::regex re("<" + tag + ">\\s*([^<]+)</" + tag + ">");
  std::smatch m;
  if (!std::regex_search(block, m, re)) {
    ADD_FAILURE() << "no <" << tag << "> in " << block;
    return 0.0;
  }
  return std::stod(m[1].str());
}

// Runs gama-local on `network`; returns its adjusted azimuths and prints
// the adjusted observations of its text report.
Adjusted Adjust(const std::string& gama, const std::string& network,
                const std::string& tag) {
  const std::string dir = test::TempDir();
  const std::string in = dir + "/" + tag + ".xml";
  const std::string xml = dir + "/" + tag + "-adj.xml";
  const std::string txt = dir + "/" + tag + "-adj.txt";
  std::ofstream(in) << network;
  const std::string cmd = "'" + gama + "' '" + in + "' --xml '" + xml +
                          "' --text '" + txt + "' > '" + dir + "/" + tag +
                          ".log' 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd << "\n" << Slurp(dir + "/" + tag + ".log");
  const std::string report = Slurp(txt);
  const std::size_t at = report.find("Adjusted observations");
  std::cout << "---- gama-local " << tag << ": adjusted observations ----\n"
            << (at == std::string::npos ? report : report.substr(at))
            << "---- end of gama-local output ----\n";
  const std::string out = Slurp(xml);
  Adjusted result;
  const std::size_t coords = out.find("<coordinates>");
  const std::size_t cov = out.find("<cov-mat>", coords);
  const std::size_t cov_end = out.find("</cov-mat>", cov);
  if (coords != std::string::npos && cov != std::string::npos) {
    const std::string m = out.substr(cov, cov_end - cov);
    const std::regex flt("<flt>([^<]+)</flt>");
    for (auto it = std::sregex_iterator(m.begin(), m.end(), flt);
         it != std::sregex_iterator(); ++it)
      result.coordinate_cov_mm2.push_back(std::stod((*it)[1].str()));
  }
  const std::regex az("<azimuth>([\\s\\S]*?)</azimuth>");
  for (auto it = std::sregex_iterator(out.begin(), out.end(), az);
       it != std::sregex_iterator(); ++it) {
    const std::string b = (*it)[1].str();
    std::smatch m;
    AdjustedAzimuth a;
    if (std::regex_search(b, m, std::regex("<from>([^<]+)</from>")))
      a.from = m[1].str();
    if (std::regex_search(b, m, std::regex("<to>([^<]+)</to>")))
      a.to = m[1].str();
    a.obs_gon = Field(b, "obs");
    a.adj_gon = Field(b, "adj");
    a.stdev_cc = Field(b, "stdev");
    result.azimuths.push_back(a);
  }
  return result;
}

double AzimuthRad(const Point& a, const Point& b) {
  return WrapRad0To2Pi(std::atan2(b.east_m - a.east_m, b.north_m - a.north_m));
}

double DistanceM(const Point& a, const Point& b) {
  return std::hypot(b.east_m - a.east_m, b.north_m - a.north_m);
}

// The synthetic two-set shaft TOP -> BOTTOM -> TOP2 (TOP fixed): BOTTOM
// and TOP2 estimated, correlated through the shared calibration.
class GamaLocal : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    test::SyntheticConfig c;
    c.seed = 11;
    c.back_to_top = true;
    const CampaignData data = test::MakeSyntheticCampaign(c, 2);
    result_ = new batch::BatchResult(RunBatch(data, batch::BatchOptions()));
    CampaignData weighted = data;
    weighted.stations[0].sigma_rad = MgonToRad(1.0);  // TOP weighted
    weighted_ =
        new batch::BatchResult(RunBatch(weighted, batch::BatchOptions()));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete weighted_;
  }
  static const ExportParameter& Station(const NetworkExport& ex,
                                        const std::string& name) {
    for (const ExportParameter& p : ex.parameters)
      if (p.kind == ExportParameter::Kind::kStation && p.station == name)
        return p;
    ADD_FAILURE() << "no station " << name;
    return ex.parameters.front();
  }
  // A station whose reference reading to `target` makes o + hz equal the
  // azimuth `az_rad` (plus `offset_rad`, a misclosure).
  static StationSpec Referenced(const std::string& name, double o_rad,
                                const std::string& target, double az_rad,
                                double offset_rad, double hz_sigma_mgon) {
    StationSpec s;
    s.name = name;
    s.reference = StationReference{
        target, RadToGon(WrapRad0To2Pi(az_rad + offset_rad - o_rad)),
        hz_sigma_mgon, 0};
    return s;
  }
  static batch::BatchResult* result_;
  static batch::BatchResult* weighted_;
};
batch::BatchResult* GamaLocal::result_ = nullptr;
batch::BatchResult* GamaLocal::weighted_ = nullptr;

TEST_F(GamaLocal, OneAzimuthKeepsValueAndSigma) {
  AZT_SKIP_WITHOUT_GAMA(gama);
  const NetworkExport ex = BuildNetworkExport(*result_, "synthetic");
  const Point bottom{"BOTTOM", 0.0, 0.0, true};
  const Point p12{"P12", 60.0, 80.0, false};
  const double o = Station(ex, "BOTTOM").value_rad;
  const AzimuthExport az = BuildAzimuthExport(
      ex, {Referenced("BOTTOM", o, "P12", AzimuthRad(bottom, p12), 0.0, 0.15)});
  ASSERT_EQ(az.azimuths.size(), 1u);
  char dist[160];
  std::snprintf(dist, sizeof(dist),
                "<obs from=\"BOTTOM\"><distance to=\"P12\" val=\"%.6f\" "
                "stdev=\"1.0\" /></obs>\n",
                DistanceM(bottom, p12));
  const std::vector<AdjustedAzimuth> adj =
      Adjust(gama,
             Network({bottom, p12}, dist, ObsElement(GamaLocalXml(az, "one"))),
             "one-azimuth")
          .azimuths;
  ASSERT_EQ(adj.size(), 1u);
  EXPECT_EQ(adj[0].from, "BOTTOM");
  EXPECT_EQ(adj[0].to, "P12");
  const double az_gon = RadToGon(az.azimuths[0].azimuth_rad);
  EXPECT_NEAR(adj[0].obs_gon, az_gon, 1e-7);
  EXPECT_NEAR(adj[0].adj_gon, az_gon, 1e-7);  // no redundancy: unchanged
  const double sigma_cc = std::sqrt(az.covariance_rad2(0, 0)) * kCcPerRad;
  EXPECT_NEAR(adj[0].stdev_cc / sigma_cc, 1.0, kSigmaRelTol)
      << "gama-local " << adj[0].stdev_cc << " cc, azt " << sigma_cc << " cc";
  std::cout << "azt: azimuth " << az_gon << " gon, sigma " << sigma_cc
            << " cc; gama-local: " << adj[0].adj_gon << " gon, "
            << adj[0].stdev_cc << " cc\n";
}

// Least-squares prediction for the network of the two-azimuth test: the
// new point P from the azimuths BOTTOM -> P, TOP2 -> P (covariance C) and
// the distance BOTTOM -> P (sigma 1 mm).
struct Prediction {
  Eigen::Matrix<double, 2, 2> A_az;  // d azimuth / d (north, east) of P
  Eigen::Matrix2d cov_p_mm2;         // adjusted P (north, east)
  Eigen::Vector2d sigma_az_cc;       // adjusted azimuths
};

Prediction Predict(const Point& s1, const Point& s2, const Point& p,
                   const Eigen::Matrix2d& C) {
  Eigen::Matrix<double, 3, 2> A;
  auto az_row = [&](const Point& s) {
    const double dn = p.north_m - s.north_m, de = p.east_m - s.east_m;
    const double d2 = dn * dn + de * de;
    return Eigen::RowVector2d(-de / d2, dn / d2);
  };
  A.row(0) = az_row(s1);
  A.row(1) = az_row(s2);
  const double d = DistanceM(s1, p);
  A.row(2) = Eigen::RowVector2d((p.north_m - s1.north_m) / d,
                                (p.east_m - s1.east_m) / d);
  Eigen::Matrix3d Sigma = Eigen::Matrix3d::Zero();
  Sigma.topLeftCorner<2, 2>() = C;
  Sigma(2, 2) = 1e-6;  // (1 mm)^2
  const Eigen::Matrix2d Qx = (A.transpose() * Sigma.inverse() * A).inverse();
  Prediction out;
  out.A_az = A.topRows<2>();
  out.cov_p_mm2 = Qx * 1e6;
  const Eigen::Matrix2d Qaz = out.A_az * Qx * out.A_az.transpose();
  out.sigma_az_cc = Qaz.diagonal().cwiseSqrt() * kCcPerRad;
  return out;
}

// gama-local's covariance of P against the prediction, element by element
// (within 1 % of the larger variance); returns P's covariance (mm^2).
Eigen::Matrix2d CheckCoordinates(const Adjusted& a, const Prediction& want,
                                 const char* what) {
  Eigen::Matrix2d got = Eigen::Matrix2d::Zero();
  EXPECT_EQ(a.coordinate_cov_mm2.size(), 3u) << what;
  if (a.coordinate_cov_mm2.size() != 3u) return got;
  got << a.coordinate_cov_mm2[0], a.coordinate_cov_mm2[1],
      a.coordinate_cov_mm2[1], a.coordinate_cov_mm2[2];
  const double scale = want.cov_p_mm2.diagonal().maxCoeff();
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      EXPECT_NEAR(got(i, j), want.cov_p_mm2(i, j), kSigmaRelTol * scale)
          << what << " (" << i << ", " << j << ")";
  std::cout << what << ": P covariance (mm^2) gama-local " << got(0, 0) << " "
            << got(0, 1) << " " << got(1, 1) << ", predicted "
            << want.cov_p_mm2(0, 0) << " " << want.cov_p_mm2(0, 1) << " "
            << want.cov_p_mm2(1, 1) << "\n";
  return got;
}

// Two azimuths from BOTTOM and TOP2 to a new point P and a distance: what
// gama-local makes of the exported covariance, with and without its
// off-diagonal, against the least-squares prediction. Compared: P's
// covariance (the network's result) and the adjusted azimuths' sigmas
// derived from it, sqrt(a Q_P a^T), and the sigma gama-local prints for the
// first azimuth of the cluster. gama-local 2.03 prints for the further
// observations of a correlated cluster a sigma that is not sqrt(a Q_P a^T)
// (here 8.15 cc instead of 8.58 cc; swapping the two azimuths swaps which
// one is off); it is printed here, not compared.
TEST_F(GamaLocal, TwoCorrelatedAzimuthsAsTheCovariancePredicts) {
  AZT_SKIP_WITHOUT_GAMA(gama);
  const NetworkExport ex = BuildNetworkExport(*result_, "synthetic");
  const Point bottom{"BOTTOM", 0.0, 0.0, true};
  const Point top2{"TOP2", 0.0, 40.0, true};
  const Point p{"P", 50.0, 20.0, false};
  // A 0.4 mgon misclosure on the second azimuth: the adjustment moves both.
  const AzimuthExport az = BuildAzimuthExport(
      ex, {Referenced("BOTTOM", Station(ex, "BOTTOM").value_rad, "P",
                      AzimuthRad(bottom, p), 0.0, 0.0),
           Referenced("TOP2", Station(ex, "TOP2").value_rad, "P",
                      AzimuthRad(top2, p), MgonToRad(0.4), 0.0)});
  ASSERT_EQ(az.azimuths.size(), 2u);
  const Eigen::Matrix2d C = az.covariance_rad2;
  const double rho = C(0, 1) / std::sqrt(C(0, 0) * C(1, 1));
  std::cout << "azt: azimuth sigmas " << std::sqrt(C(0, 0)) * kCcPerRad << ", "
            << std::sqrt(C(1, 1)) * kCcPerRad << " cc, correlation " << rho
            << "\n";
  ASSERT_GT(std::abs(rho), 0.3) << "the test needs a real correlation";
  char dist[160];
  std::snprintf(dist, sizeof(dist),
                "<obs from=\"BOTTOM\"><distance to=\"P\" val=\"%.6f\" "
                "stdev=\"1.0\" /></obs>\n",
                DistanceM(bottom, p));
  AzimuthExport uncorrelated = az;
  uncorrelated.covariance_rad2(0, 1) = uncorrelated.covariance_rad2(1, 0) = 0;
  const Prediction want = Predict(bottom, top2, p, C);
  const Prediction want0 =
      Predict(bottom, top2, p, Eigen::Matrix2d(C.diagonal().asDiagonal()));
  // The off-diagonal matters here: without it P's variances and the
  // azimuths' sigmas differ by > 5 %.
  EXPECT_GT((want.sigma_az_cc.array() / want0.sigma_az_cc.array() - 1.0)
                .abs()
                .maxCoeff(),
            0.05);
  EXPECT_GT(
      (want.cov_p_mm2.diagonal().array() / want0.cov_p_mm2.diagonal().array() -
       1.0)
          .abs()
          .maxCoeff(),
      0.05);
  const std::vector<Point> pts = {bottom, top2, p};
  const Adjusted adj =
      Adjust(gama, Network(pts, dist, ObsElement(GamaLocalXml(az, "two"))),
             "two-azimuths");
  const Adjusted adj0 = Adjust(
      gama, Network(pts, dist, ObsElement(GamaLocalXml(uncorrelated, "two"))),
      "two-azimuths-off-diagonal-removed");
  ASSERT_EQ(adj.azimuths.size(), 2u);
  ASSERT_EQ(adj0.azimuths.size(), 2u);
  const Eigen::Matrix2d q = CheckCoordinates(adj, want, "correlated");
  const Eigen::Matrix2d q0 = CheckCoordinates(adj0, want0, "off-diagonal 0");
  const Eigen::Vector2d sigma =
      (want.A_az * q * 1e-6 * want.A_az.transpose()).diagonal().cwiseSqrt() *
      kCcPerRad;
  const Eigen::Vector2d sigma0 =
      (want0.A_az * q0 * 1e-6 * want0.A_az.transpose()).diagonal().cwiseSqrt() *
      kCcPerRad;
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(adj.azimuths[i].from, az.azimuths[i].from);
    EXPECT_NEAR(adj.azimuths[i].obs_gon, RadToGon(az.azimuths[i].azimuth_rad),
                1e-7);
    EXPECT_NEAR(sigma(i) / want.sigma_az_cc(i), 1.0, kSigmaRelTol) << i;
    EXPECT_NEAR(sigma0(i) / want0.sigma_az_cc(i), 1.0, kSigmaRelTol) << i;
    std::cout << "azimuth " << adj.azimuths[i].from << " -> "
              << adj.azimuths[i].to << ": sigma from gama-local's P "
              << sigma(i) << " cc (predicted " << want.sigma_az_cc(i)
              << "; gama-local prints " << adj.azimuths[i].stdev_cc
              << "), without the off-diagonal " << sigma0(i)
              << " cc (predicted " << want0.sigma_az_cc(i)
              << "; gama-local prints " << adj0.azimuths[i].stdev_cc << ")\n";
  }
  // The first observation of the cluster: gama-local's own sigma.
  EXPECT_NEAR(adj.azimuths[0].stdev_cc / want.sigma_az_cc(0), 1.0,
              kSigmaRelTol);
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(adj0.azimuths[i].stdev_cc / want0.sigma_az_cc(i), 1.0,
                kSigmaRelTol);
}

// A weighted datum (TOP, 1 mgon) exported with its sigma included, merged
// into a network that does not hold the datum: gama-local's sigma of the
// azimuth is the station sigma of azt's own joint adjustment (within 2 %);
// the default, conditional export gives the smaller fixed-datum sigma.
TEST_F(GamaLocal, WeightedDatumSigmaIncludedGivesTheJointSigma) {
  AZT_SKIP_WITHOUT_GAMA(gama);
  const Point bottom{"BOTTOM", 0.0, 0.0, true};
  const Point p12{"P12", 60.0, 80.0, false};
  char dist[160];
  std::snprintf(dist, sizeof(dist),
                "<obs from=\"BOTTOM\"><distance to=\"P12\" val=\"%.6f\" "
                "stdev=\"1.0\" /></obs>\n",
                DistanceM(bottom, p12));
  double joint_sigma_cc = 0.0;
  for (const batch::StationEstimate& s : weighted_->stations)
    if (s.name == "BOTTOM") joint_sigma_cc = s.sigma_rad * kCcPerRad;
  ASSERT_GT(joint_sigma_cc, 0.0);
  double sigma_cc[2] = {0.0, 0.0};
  for (int include = 0; include < 2; ++include) {
    ExportOptions o;
    o.include_datum_sigma = include == 1;
    const NetworkExport ex = BuildNetworkExport(*weighted_, "synthetic", o);
    for (const ExportParameter& p : ex.parameters) EXPECT_NE(p.station, "TOP");
    const double o_rad = Station(ex, "BOTTOM").value_rad;
    const AzimuthExport az =
        BuildAzimuthExport(ex, {Referenced("BOTTOM", o_rad, "P12",
                                           AzimuthRad(bottom, p12), 0.0, 0.0)});
    const std::string xml = GamaLocalXml(az, "weighted datum");
    EXPECT_NE(xml.find(include ? "INCLUDES the datum" : "CONDITIONAL ON THE"),
              std::string::npos);
    const auto adj = Adjust(gama, Network({bottom, p12}, dist, ObsElement(xml)),
                            include ? "datum-sigma-included" : "conditional")
                         .azimuths;
    ASSERT_EQ(adj.size(), 1u);
    sigma_cc[include] = adj[0].stdev_cc;
  }
  std::printf(
      "weighted datum 1 mgon: azt joint sigma(BOTTOM) %.4f cc; "
      "gama-local with the datum sigma %.4f cc, conditional %.4f cc\n",
      joint_sigma_cc, sigma_cc[1], sigma_cc[0]);
  EXPECT_NEAR(sigma_cc[1] / joint_sigma_cc, 1.0, 0.02);
  // The datum's 1 mgon = 10 cc adds in quadrature to the conditional sigma.
  EXPECT_GT(sigma_cc[1] * sigma_cc[1] - sigma_cc[0] * sigma_cc[0], 0.9 * 100);
}

}  // namespace
}  // namespace azt
