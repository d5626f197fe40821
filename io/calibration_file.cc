#include "io/calibration_file.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "io/atomic_file.h"
#include "io/errors.h"
#include "io/text_format.h"
#include "io/yaml_check.h"

namespace azt {
namespace {

constexpr char kFormat[] = "azt-calibration/1";
// Relative agreement demanded between sqrt(C_ii) and the written sigma
// (both written with 10 significant digits).
constexpr double kSigmaAgreement = 1e-4;
// Relative asymmetry |C_ij - C_ji| / sqrt(C_ii C_jj) tolerated.
constexpr double kSymmetryTolerance = 1e-8;

std::string OptNum(const std::optional<double>& v) {
  return v ? StrPrintf("%.10g", *v) : std::string("null");
}

}  // namespace

std::vector<std::string> CalibrationFile::Parameters() const {
  std::vector<std::string> p;
  if (delta_gon) p.push_back("delta");
  if (epsilon_mgon) p.push_back("epsilon");
  for (int i = 0; i < 3; ++i)
    if (scale_ppm[i]) p.push_back(std::string("gyro_scale_") + "xyz"[i]);
  return p;
}

std::vector<std::string> CalibrationFile::Units() const {
  std::vector<std::string> u;
  for (const std::string& p : Parameters())
    u.push_back(p.rfind("gyro_scale", 0) == 0 ? "ppm" : "mgon");
  return u;
}

std::string FormatCalibrationFile(const CalibrationFile& c) {
  const std::vector<std::string> params = c.Parameters();
  const std::vector<std::string> units = c.Units();
  std::ostringstream y;
  y << "# azt calibration: IMU-to-GAP1 misalignment (delta, epsilon; "
       "docs/conventions.md) and\n"
       "# gyro scale factors, estimated by `azt calibrate` (batch "
       "adjustment of a\n"
       "# calibration campaign). Use it from a campaign with\n"
       "#   calibration: <this file>\n"
       "# Units: delta gon (its sigma mgon), epsilon mgon, scale factors ppm "
       "of the\n"
       "# IMU case axes x fwd, y left, z up (omega_measured = (1 + s) "
       "omega_true).\n"
       "# null: not determined by the calibration campaign, not used.\n"
       "# The covariance is that of the non-null parameters, in the units "
       "listed.\n";
  y << "format: " << kFormat << "\n";
  y << "azt_version: " << YamlQuoted(c.azt_version) << "\n";
  y << "date_utc: " << YamlQuoted(c.date_utc) << "\n";
  y << "source_campaign: {name: " << YamlQuoted(c.source_campaign_name)
    << ", file: " << YamlQuoted(c.source_campaign_file) << "}\n";
  if (!c.imu_id.empty()) y << "imu: {id: " << YamlQuoted(c.imu_id) << "}\n";
  y << "imu_to_gap1_offset_gon: " << OptNum(c.delta_gon) << "   # delta\n";
  y << "imu_to_gap1_offset_sigma_mgon: "
    << (c.delta_gon ? StrPrintf("%.10g", c.delta_sigma_mgon) : "null") << "\n";
  y << "imu_to_gap1_tilt_mgon: " << OptNum(c.epsilon_mgon) << "   # epsilon\n";
  y << "imu_to_gap1_tilt_sigma_mgon: "
    << (c.epsilon_mgon ? StrPrintf("%.10g", c.epsilon_sigma_mgon) : "null")
    << "\n";
  y << "gyro_scale_ppm: [" << OptNum(c.scale_ppm[0]) << ", "
    << OptNum(c.scale_ppm[1]) << ", " << OptNum(c.scale_ppm[2])
    << "]   # x, y, z\n";
  y << "gyro_scale_sigma_ppm: [";
  for (int i = 0; i < 3; ++i) {
    y << (i ? ", " : "")
      << (c.scale_ppm[i] ? StrPrintf("%.10g", c.scale_sigma_ppm[i]) : "null");
  }
  y << "]\n";
  y << "covariance:\n  parameters: [";
  for (std::size_t i = 0; i < params.size(); ++i)
    y << (i ? ", " : "") << params[i];
  y << "]\n  units: [";
  for (std::size_t i = 0; i < units.size(); ++i)
    y << (i ? ", " : "") << units[i];
  y << "]\n  matrix:";
  if (params.empty()) y << " []";
  y << "\n";
  for (std::size_t i = 0; i < params.size(); ++i) {
    y << "    - [";
    for (std::size_t j = 0; j < params.size(); ++j)
      y << (j ? ", " : "")
        << StrPrintf("%.10g",
                     c.covariance(static_cast<int>(i), static_cast<int>(j)));
    y << "]\n";
  }
  if (c.variance_factor)
    y << "variance_factor: " << StrPrintf("%.10g", *c.variance_factor) << "\n";
  return y.str();
}

void WriteCalibrationFile(const std::string& path, const CalibrationFile& c) {
  WriteFileAtomically(path, FormatCalibrationFile(c));
}

namespace {

const std::vector<std::string> kTopKeys = {"format",
                                           "azt_version",
                                           "date_utc",
                                           "source_campaign",
                                           "imu",
                                           "imu_to_gap1_offset_gon",
                                           "imu_to_gap1_offset_sigma_mgon",
                                           "imu_to_gap1_tilt_mgon",
                                           "imu_to_gap1_tilt_sigma_mgon",
                                           "gyro_scale_ppm",
                                           "gyro_scale_sigma_ppm",
                                           "covariance",
                                           "variance_factor"};
const char kWhere[] = "the calibration file";

// A scalar, possibly empty (the descriptive strings).
std::string Text(const YamlCheck& r, const YAML::Node& n,
                 const std::string& what) {
  if (!n.IsScalar()) r.Fail(n, what + ": a string expected");
  return n.Scalar();
}

// format, azt_version, date_utc, source_campaign, imu.
void ReadHeader(const YamlCheck& r, const YAML::Node& root,
                CalibrationFile* c) {
  const YAML::Node format = r.Required(root, "format", kWhere);
  if (Text(r, format, "format") != kFormat) {
    r.Fail(format, std::string("format: '") + kFormat + "' expected, got '" +
                       format.Scalar() + "'");
  }
  if (root["azt_version"])
    c->azt_version = Text(r, root["azt_version"], "azt_version");
  if (root["date_utc"]) c->date_utc = Text(r, root["date_utc"], "date_utc");
  if (const YAML::Node s = root["source_campaign"]) {
    r.RequireMap(s, "source_campaign");
    r.CheckKeys(s, "source_campaign", {"name", "file"});
    if (s["name"])
      c->source_campaign_name = Text(r, s["name"], "source_campaign.name");
    if (s["file"])
      c->source_campaign_file = Text(r, s["file"], "source_campaign.file");
  }
  if (const YAML::Node s = root["imu"]) {
    r.RequireMap(s, "imu");
    r.CheckKeys(s, "imu", {"id"});
    if (s["id"]) c->imu_id = Text(r, s["id"], "imu.id");
  }
}

// A sigma: > 0, in the unit of its key.
double Sigma(const YamlCheck& r, const YAML::Node& n, const std::string& what) {
  const std::string unit = what.substr(what.rfind('_') + 1);
  return r.NumberIn(n, what, Range::Above(0, unit));
}

// A value and its sigma: both given (sigma > 0) or both null.
void ReadValueAndSigma(const YamlCheck& r, const YAML::Node& root,
                       const std::string& key, const std::string& sigma_key,
                       std::optional<double>* value, double* sigma) {
  const YAML::Node v = r.Required(root, key, kWhere);
  *value = r.NumberOrNull(v, key);
  const YAML::Node s = root[sigma_key];
  if (*value) {
    if (!s || YamlCheck::IsNull(s)) {
      r.Fail(s ? s : v,
             sigma_key + ": a sigma > 0 expected for the given " + key);
    }
    *sigma = Sigma(r, s, sigma_key);
  } else if (s && !YamlCheck::IsNull(s)) {
    r.Fail(s, sigma_key + ": null expected, as " + key + " is null");
  }
}

// gyro_scale_ppm and gyro_scale_sigma_ppm: [x, y, z], null where
// undetermined.
void ReadScales(const YamlCheck& r, const YAML::Node& root,
                CalibrationFile* c) {
  const YAML::Node v = r.Required(root, "gyro_scale_ppm", kWhere);
  if (!v.IsSequence() || v.size() != 3)
    r.Fail(v, "gyro_scale_ppm: a list [x, y, z] of numbers or null expected");
  const YAML::Node s = root["gyro_scale_sigma_ppm"];
  bool any = false;
  for (int i = 0; i < 3; ++i) {
    c->scale_ppm[i] = r.NumberOrNull(v[i], "gyro_scale_ppm");
    any |= c->scale_ppm[i].has_value();
  }
  if (any && (!s || !s.IsSequence() || s.size() != 3)) {
    r.Fail(s ? s : v,
           "gyro_scale_sigma_ppm: a list [x, y, z] of sigmas > 0 (null where "
           "the scale is null) expected");
  }
  for (int i = 0; i < 3 && s && s.IsSequence() && s.size() == 3; ++i) {
    if (c->scale_ppm[i]) {
      c->scale_sigma_ppm[i] = Sigma(r, s[i], "gyro_scale_sigma_ppm");
    } else if (!YamlCheck::IsNull(s[i])) {
      r.Fail(s[i],
             "gyro_scale_sigma_ppm: null expected where gyro_scale_ppm is "
             "null");
    }
  }
}

// covariance.parameters / units: exactly `want`.
void CheckNames(const YamlCheck& r, const YAML::Node& n,
                const std::vector<std::string>& want, const char* what) {
  std::string expected;
  for (const auto& w : want) expected += (expected.empty() ? "" : ", ") + w;
  bool ok = n.IsSequence() && n.size() == want.size();
  for (std::size_t i = 0; ok && i < want.size(); ++i)
    ok = n[i].IsScalar() && n[i].Scalar() == want[i];
  if (!ok) {
    r.Fail(n, std::string("covariance.") + what + ": [" + expected +
                  "] expected (the non-null parameters, in this order)");
  }
}

// The matrix: symmetric, its diagonal the sigmas squared, positive
// definite.
void CheckCovariance(const YamlCheck& r, const YAML::Node& m,
                     const CalibrationFile& c) {
  const std::vector<std::string> params = c.Parameters();
  const int k = static_cast<int>(params.size());
  std::vector<double> sigma;
  if (c.delta_gon) sigma.push_back(c.delta_sigma_mgon);
  if (c.epsilon_mgon) sigma.push_back(c.epsilon_sigma_mgon);
  for (int i = 0; i < 3; ++i)
    if (c.scale_ppm[i]) sigma.push_back(c.scale_sigma_ppm[i]);
  for (int i = 0; i < k; ++i) {
    const double d = c.covariance(i, i);
    if (!(d > 0.0) ||
        !(std::abs(std::sqrt(d) - sigma[i]) <= kSigmaAgreement * sigma[i])) {
      r.Fail(m[i][i], "covariance.matrix: diagonal of " + params[i] + " (" +
                          StrPrintf("%.10g", d) +
                          ") expected to be its sigma squared (" +
                          StrPrintf("%.10g", sigma[i] * sigma[i]) + ")");
    }
    for (int j = 0; j < i; ++j) {
      const double scale = std::sqrt(c.covariance(i, i) * c.covariance(j, j));
      if (!(std::abs(c.covariance(i, j) - c.covariance(j, i)) <=
            kSymmetryTolerance * scale)) {
        r.Fail(m[i][j], "covariance.matrix: symmetric matrix expected (" +
                            params[i] + ", " + params[j] + ")");
      }
    }
  }
  if (k > 0) {
    Eigen::LLT<Eigen::MatrixXd> llt(c.covariance);
    if (llt.info() != Eigen::Success) {
      r.Fail(m,
             "covariance.matrix: positive definite matrix expected "
             "(correlations beyond +-1?)");
    }
  }
}

// covariance: {parameters, units, matrix} of the non-null parameters.
void ReadCovariance(const YamlCheck& r, const YAML::Node& root,
                    CalibrationFile* c) {
  const std::vector<std::string> params = c->Parameters();
  const int k = static_cast<int>(params.size());
  const YAML::Node cov = r.Required(root, "covariance", kWhere);
  r.RequireMap(cov, "covariance");
  r.CheckKeys(cov, "covariance", {"parameters", "units", "matrix"});
  CheckNames(r, r.Required(cov, "parameters", "covariance"), params,
             "parameters");
  CheckNames(r, r.Required(cov, "units", "covariance"), c->Units(), "units");
  const YAML::Node m = r.Required(cov, "matrix", "covariance");
  if (!m.IsSequence() || static_cast<int>(m.size()) != k)
    r.Fail(m, "covariance.matrix: " + std::to_string(k) + " rows expected");
  c->covariance.resize(k, k);
  for (int i = 0; i < k; ++i) {
    const YAML::Node row = m[i];
    if (!row.IsSequence() || static_cast<int>(row.size()) != k)
      r.Fail(row, "covariance.matrix row " + std::to_string(i + 1) + ": " +
                      std::to_string(k) + " numbers expected");
    for (int j = 0; j < k; ++j)
      c->covariance(i, j) = r.Number(row[j], "covariance.matrix");
  }
  CheckCovariance(r, m, *c);
}

}  // namespace

CalibrationFile LoadCalibrationFile(const std::string& path) {
  const YamlCheck r(path);
  const YAML::Node loaded = LoadYamlFile(path, "calibration file");
  const YAML::Node& root = loaded;
  if (!root.IsMap())
    throw InputError(path, 1,
                     "a calibration mapping (format, imu_to_gap1_offset_gon, "
                     "...) expected");
  r.CheckKeys(root, kWhere, kTopKeys);
  CalibrationFile c;
  c.path = path;
  ReadHeader(r, root, &c);
  ReadValueAndSigma(r, root, "imu_to_gap1_offset_gon",
                    "imu_to_gap1_offset_sigma_mgon", &c.delta_gon,
                    &c.delta_sigma_mgon);
  ReadValueAndSigma(r, root, "imu_to_gap1_tilt_mgon",
                    "imu_to_gap1_tilt_sigma_mgon", &c.epsilon_mgon,
                    &c.epsilon_sigma_mgon);
  ReadScales(r, root, &c);
  if (root["variance_factor"]) {
    c.variance_factor =
        r.NumberIn(root["variance_factor"], "variance_factor", Range::Above(0));
  }
  ReadCovariance(r, root, &c);
  return c;
}

}  // namespace azt
