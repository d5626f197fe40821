// The plausibility checks of estimator/plausibility.h on synthetic sets:
// each fires on its mistake and stays quiet on clean data.
#include "estimator/plausibility.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "io/errors.h"
#include "models/angle.h"
#include "models/earth.h"
#include "models/imu_noise.h"
#include "tests/test_util.h"

namespace azt {
namespace {

constexpr double kLatitudeDeg = 47.408;
constexpr double kRateHz = 100.0;

PlausibilityContext Context() {
  PlausibilityContext c;
  c.site.latitude_rad = DegToRad(kLatitudeDeg);
  c.site.height_m = 560.0;
  c.imu.arw_deg_per_h_per_sqrt_hz = 0.55;
  c.imu.bias_instability_deg_per_h = 0.025;
  c.imu.bias_offset_deg_per_h = 2.0;
  c.imu.accel_noise_mg_per_sqrt_hz = 0.12;
  c.imu.accel_bias_mg = 0.05;
  c.ac_sigma_rad = MgonToRad(0.5);
  return c;
}

// A level platform at heading psi resting for `rest_s` in each of `rests`
// periods: omega_c = (w cos(phi) cos(psi), w cos(phi) sin(psi), w sin(phi))
// (case x forward, y left, z up), f_c = (0, 0, gamma), plus the given bias
// and white noise of the context's ARW / accelerometer noise.
SetData LevelSet(double heading_rad, const Eigen::Vector3d& bias_rad_s,
                 int rests, double rest_s, std::uint32_t seed) {
  const PlausibilityContext ctx = Context();
  const double phi = ctx.site.latitude_rad;
  const double w = kEarthRateRadPerS;
  const Eigen::Vector3d omega(w * std::cos(phi) * std::cos(heading_rad),
                              w * std::cos(phi) * std::sin(heading_rad),
                              w * std::sin(phi));
  const double gamma = NormalGravityMPerS2(phi, ctx.site.height_m);
  const double sigma_w = WhiteRateSigmaPerSampleRadPerS(
      ctx.imu.arw_deg_per_h_per_sqrt_hz, kRateHz);
  const double sigma_f =
      MgToMPerS2(ctx.imu.accel_noise_mg_per_sqrt_hz) * std::sqrt(kRateHz);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01;
  SetData s;
  s.name = "set01";
  s.imu_file = "set01_imu.csv";
  s.rate_hz = kRateHz;
  const std::size_t per = static_cast<std::size_t>(rest_s * kRateHz);
  for (int p = 0; p < rests; ++p) {
    StaticPeriod sp;
    sp.begin = s.samples.size();
    sp.t0_s = sp.begin / kRateHz;
    for (std::size_t i = 0; i < per; ++i) {
      ImuSample x;
      x.time_s = s.samples.size() / kRateHz;
      x.omega_ib_c_rad_s =
          omega + bias_rad_s +
          sigma_w * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
      x.f_ib_c_m_s2 = Eigen::Vector3d(0, 0, gamma) +
                      sigma_f * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
      s.samples.push_back(x);
    }
    sp.end = s.samples.size();
    sp.t1_s = (sp.end - 1) / kRateHz;
    s.static_periods.push_back(sp);
  }
  return s;
}

void AddReading(SetData* s, const std::string& station, int period,
                double hz_gon, int face, double v_gon = 100.0) {
  AcObservation a;
  a.station = station;
  a.period = period;
  const StaticPeriod& p = s->static_periods[period];
  a.time_s = p.t0_s + 1.0 + static_cast<double>(s->ac.size());
  a.hz_rad = GonToRad(hz_gon);
  a.v_rad = GonToRad(v_gon);
  a.face = face;
  a.source_file = "set01_tps.txt";
  a.source_line = static_cast<int>(s->ac.size()) + 2;
  s->ac.push_back(a);
}

std::string ErrorOf(const SetData& s) {
  try {
    CheckSetPlausibility(Context(), s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool Has(const std::vector<Finding>& f, const std::string& check,
         FindingSeverity severity) {
  for (const Finding& x : f)
    if (x.check == check && x.severity == severity) return true;
  return false;
}

// Clean data over many seeds, with the switch-on bias at the corners of the
// campaign's bound (2 deg/h per axis): not one finding.
TEST(Plausibility, QuietOnCleanSets) {
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const double b = DegPerHToRadPerS(2.0) * ((seed % 2) ? 1.0 : -1.0);
    SetData s = LevelSet(0.3 * seed, Eigen::Vector3d(b, -b, b), 2, 30.0, seed);
    for (int k = 0; k < 4; ++k) {
      const double noise_gon = MgonToGon(0.5) * ((k % 3) - 1.0);
      AddReading(&s, "TOP", 0, 37.12345 + noise_gon, 1 + k % 2);
      AddReading(&s, "BOTTOM", 1, 112.87654 - noise_gon, 1 + k % 2);
    }
    std::vector<Finding> f;
    ASSERT_NO_THROW(f = CheckSetPlausibility(Context(), s)) << "seed " << seed;
    EXPECT_TRUE(f.empty()) << "seed " << seed << ": " << f.front().message;
  }
}

TEST(Plausibility, GyroInRadPerSUnderDegPerSHeaderIsAnError) {
  SetData s = LevelSet(0.5, Eigen::Vector3d::Zero(), 2, 30.0, 3);
  for (ImuSample& x : s.samples) x.omega_ib_c_rad_s *= kPi / 180.0;
  const std::string e = ErrorOf(s);
  EXPECT_NE(e.find("set01_imu.csv"), std::string::npos) << e;
  EXPECT_NE(e.find("t = 0.00 .. 29.99 s"), std::string::npos) << e;
  EXPECT_NE(e.find("rad/s under a (deg/s) header"), std::string::npos) << e;
}

TEST(Plausibility, DeltaAnglesReadAsRatesIsAnError) {
  SetData s = LevelSet(0.5, Eigen::Vector3d::Zero(), 1, 30.0, 4);
  for (ImuSample& x : s.samples) x.omega_ib_c_rad_s /= kRateHz;
  const std::string e = ErrorOf(s);
  EXPECT_NE(e.find("delta angles"), std::string::npos) << e;
}

// A bias of 6x the campaign's bound: not a unit mistake; a warning (the
// bound the batch's bias prior uses is too tight).
TEST(Plausibility, BiasBeyondTheBoundIsAWarning) {
  const double b = DegPerHToRadPerS(12.0);
  SetData s = LevelSet(0.0, Eigen::Vector3d(b, 0, b), 1, 60.0, 5);
  std::vector<Finding> f;
  ASSERT_NO_THROW(f = CheckSetPlausibility(Context(), s));
  EXPECT_TRUE(Has(f, "gyro_rate_at_rest", FindingSeverity::kWarning));
}

// A flipped gyro z: the rate norm is unchanged, the up component has the
// wrong sign.
TEST(Plausibility, FlippedGyroAxisIsRejected) {
  SetData s = LevelSet(1.0, Eigen::Vector3d::Zero(), 1, 60.0, 6);
  for (ImuSample& x : s.samples) x.omega_ib_c_rad_s.z() *= -1.0;
  std::vector<Finding> f;
  ASSERT_NO_THROW(f = CheckSetPlausibility(Context(), s));
  ASSERT_TRUE(Has(f, "gyro_up_component", FindingSeverity::kModelRejected));
  EXPECT_NE(f.front().message.find("sign is reversed"), std::string::npos);
}

// S instead of N reverses the sign (rejected); the equator instead of
// 47.4 deg N (11 deg/h off the up component) is a warning.
TEST(Plausibility, WrongLatitudeIsReported) {
  SetData s = LevelSet(1.0, Eigen::Vector3d::Zero(), 1, 60.0, 7);
  PlausibilityContext ctx = Context();
  ctx.site.latitude_rad = DegToRad(-kLatitudeDeg);
  EXPECT_TRUE(Has(CheckSetPlausibility(ctx, s), "gyro_up_component",
                  FindingSeverity::kModelRejected));
  ctx.site.latitude_rad = 0.0;
  EXPECT_TRUE(Has(CheckSetPlausibility(ctx, s), "gyro_up_component",
                  FindingSeverity::kWarning));
}

TEST(Plausibility, AccelerationsInMPerS2UnderGHeaderIsAnError) {
  SetData s = LevelSet(0.5, Eigen::Vector3d::Zero(), 1, 30.0, 8);
  for (ImuSample& x : s.samples) x.f_ib_c_m_s2 *= kStandardGravityMPerS2;
  const std::string e = ErrorOf(s);
  EXPECT_NE(e.find("wrong unit"), std::string::npos) << e;
}

// No rest found: the median |f| of the log names m/s^2 under (g); a log
// in the right unit gives no hint.
TEST(Plausibility, NoRestCauseNamesAccelerometerUnits) {
  SetData s = LevelSet(0.5, Eigen::Vector3d::Zero(), 1, 30.0, 15);
  EXPECT_EQ(NoRestCause(Context(), s), "");
  for (ImuSample& x : s.samples) x.f_ib_c_m_s2 *= kStandardGravityMPerS2;
  EXPECT_NE(NoRestCause(Context(), s).find("m/s^2 under a (g) header"),
            std::string::npos);
}

// 5 % off is a warning; 1 % (10 mg, like real offsets) is quiet.
TEST(Plausibility, AccelerometerScaleOffIsAWarning) {
  SetData s = LevelSet(0.5, Eigen::Vector3d::Zero(), 1, 30.0, 9);
  for (ImuSample& x : s.samples) x.f_ib_c_m_s2 *= 1.01;
  EXPECT_TRUE(CheckSetPlausibility(Context(), s).empty());
  for (ImuSample& x : s.samples) x.f_ib_c_m_s2 *= 1.05 / 1.01;
  EXPECT_TRUE(Has(CheckSetPlausibility(Context(), s), "accel_at_rest",
                  FindingSeverity::kWarning));
}

// The real KVH 1750 record of shared/data (30 s at rest, JMU Wuerzburg,
// latitude about 49.78 deg; z bias about 6 deg/h, |f| 6 mg low), with the
// data sheet's ARW 0.7 and the paper's bias bound 2 deg/h: no error, no
// rejection.
TEST(Plausibility, RealKvhRecordIsNotRejected) {
  AZT_SKIP_WITHOUT_SHARED_DATA(jsonl, "kvh1750_static_250hz.jsonl");
  std::ifstream in(jsonl);
  std::string line;
  auto value = [&](const std::string& key) {
    const std::size_t at = line.find("\"" + key + "\":");
    EXPECT_NE(at, std::string::npos) << key;
    return std::stod(line.substr(at + key.size() + 3));
  };
  SetData s;
  s.name = "real";
  s.imu_file = jsonl;
  s.rate_hz = 250.0;
  while (std::getline(in, line)) {
    ImuSample x;
    x.time_s = value("stamp");
    x.omega_ib_c_rad_s = DegToRad(1.0) *
                         Eigen::Vector3d(value("wx"), value("wy"), value("wz"));
    x.f_ib_c_m_s2 = Eigen::Vector3d(value("ax"), value("ay"), value("az"));
    s.samples.push_back(x);
  }
  ASSERT_GT(s.samples.size(), 7000u);
  StaticPeriod p;
  p.end = s.samples.size();
  p.t0_s = s.samples.front().time_s;
  p.t1_s = s.samples.back().time_s;
  s.static_periods.push_back(p);
  PlausibilityContext ctx = Context();
  ctx.site.latitude_rad = DegToRad(49.78);
  ctx.site.height_m = 200.0;
  ctx.imu.arw_deg_per_h_per_sqrt_hz = 0.7;
  std::vector<Finding> f;
  ASSERT_NO_THROW(f = CheckSetPlausibility(ctx, s));
  for (const Finding& x : f) {
    EXPECT_NE(x.severity, FindingSeverity::kModelRejected) << x.message;
    std::cout << x.check << ": " << x.message << "\n";
  }
}

TEST(Plausibility, FaceTwoNotReducedIsAnErrorAtItsLine) {
  SetData s = LevelSet(0.5, Eigen::Vector3d::Zero(), 1, 30.0, 10);
  AddReading(&s, "TOP", 0, 37.12345, 1);
  AddReading(&s, "TOP", 0, 237.12351, 1);  // face II, no face column
  const std::string e = ErrorOf(s);
  EXPECT_EQ(e.rfind("set01_tps.txt:3:", 0), 0u) << e;
  EXPECT_NE(e.find("face-II reading not reduced"), std::string::npos) << e;
  EXPECT_NE(e.find("set01_tps.txt:2"), std::string::npos) << e;
}

// Degrees in a gon file: face I at H, face II written as H + 180 and
// V_II = 360 - V_I; after the reduction they differ by 20 gon in Hz and
// 40 gon in V.
TEST(Plausibility, DegreesWrittenAsGonIsAnError) {
  SetData s = LevelSet(0.5, Eigen::Vector3d::Zero(), 1, 30.0, 11);
  const double h = GonToDeg(37.12345), v = GonToDeg(100.0);
  AddReading(&s, "TOP", 0, h, 1, v);
  AddReading(&s, "TOP", 0, WrapGon0To400(h + 180.0 - 200.0), 2,
             400.0 - (360.0 - v));
  const std::string e = ErrorOf(s);
  EXPECT_NE(e.find("in degrees"), std::string::npos) << e;
}

TEST(Plausibility, TwoStationsInOneRestNameTheMinority) {
  SetData s = LevelSet(0.5, Eigen::Vector3d::Zero(), 2, 30.0, 12);
  AddReading(&s, "TOP", 0, 37.12345, 1);
  AddReading(&s, "TOP", 0, 37.12345, 2);
  AddReading(&s, "BOTTOM", 1, 112.87654, 1);
  AddReading(&s, "TOP", 1, 112.87654, 2);  // a BOTTOM reading labelled TOP
  AddReading(&s, "BOTTOM", 1, 112.87654, 1);
  const std::string e = ErrorOf(s);
  EXPECT_EQ(e.rfind("set01_tps.txt:5:", 0), 0u) << e;
  EXPECT_NE(e.find("rest 2 of set set01"), std::string::npos) << e;
  EXPECT_NE(e.find("wrong station (here TOP)"), std::string::npos) << e;
}

TEST(Plausibility, SpreadBeyondSigmaAcIsAWarning) {
  SetData s = LevelSet(0.5, Eigen::Vector3d::Zero(), 1, 30.0, 13);
  AddReading(&s, "TOP", 0, 37.12345, 1);
  AddReading(&s, "TOP", 0, 37.12345, 2);
  AddReading(&s, "TOP", 0, 37.12345, 1);
  AddReading(&s, "TOP", 0, 37.12345 + MgonToGon(30.0), 2);  // a blunder
  std::vector<Finding> f;
  ASSERT_NO_THROW(f = CheckSetPlausibility(Context(), s));
  ASSERT_TRUE(Has(f, "tps_hz_spread", FindingSeverity::kWarning));
  EXPECT_EQ(f.front().where, "set01_tps.txt:5");
}

TEST(Plausibility, ZenithSpreadIsAWarning) {
  SetData s = LevelSet(0.5, Eigen::Vector3d::Zero(), 1, 30.0, 14);
  AddReading(&s, "TOP", 0, 37.12345, 1, 100.0);
  AddReading(&s, "TOP", 0, 37.12345, 1, 103.0);
  const std::vector<Finding> f = CheckSetPlausibility(Context(), s);
  EXPECT_TRUE(Has(f, "tps_zenith_spread", FindingSeverity::kWarning));
}

TEST(Plausibility, ZenithFarFromHorizontalIsAWarning) {
  SetData s = LevelSet(0.5, Eigen::Vector3d::Zero(), 1, 30.0, 16);
  AddReading(&s, "TOP", 0, 37.12345, 1, 140.0);  // steep, but plausible
  EXPECT_TRUE(CheckSetPlausibility(Context(), s).empty());
  AddReading(&s, "TOP", 0, 37.12345, 1, 10.0);
  EXPECT_TRUE(Has(CheckSetPlausibility(Context(), s), "tps_zenith",
                  FindingSeverity::kWarning));
}

TEST(Plausibility, NoKnownStationIsAnError) {
  CampaignData c;
  c.stations.push_back({"TOP", false, 0.0, 0.0});
  c.stations.push_back({"BOTTOM", false, 0.0, 0.0});
  try {
    CheckDatum(c, "campaign.yaml", 12);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("campaign.yaml:12:", 0), 0u);
    EXPECT_NE(std::string(e.what()).find("no station is known"),
              std::string::npos);
  }
  c.stations[1].known = true;
  EXPECT_NO_THROW(CheckDatum(c, "campaign.yaml", 12));
}

TEST(Plausibility, KnownStationsThatDisagreeAreReported) {
  CampaignData c;
  c.stations.push_back({"A", true, GonToRad(10.0), MgonToRad(0.2)});
  c.stations.push_back({"B", true, GonToRad(50.0), MgonToRad(0.2)});
  ProcessResult r;
  TransferResult t;
  t.set = "set01";
  t.from = "A";
  t.to = "B";
  t.sigma_rad = MgonToRad(1.0);
  // Agreeing within 2 sigma: quiet.
  t.orientation_offset_rad = GonToRad(40.0) + MgonToRad(2.0);
  r.transfers.push_back(t);
  EXPECT_TRUE(CheckKnownStationTransfers(c, r).empty());
  // 10 mgon off: sigma = sqrt(1 + 0.04 + 0.04) mgon, z = 9.6.
  r.transfers[0].orientation_offset_rad = GonToRad(40.0) + MgonToRad(10.0);
  const std::vector<Finding> f = CheckKnownStationTransfers(c, r);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].check, "datum_consistency");
  EXPECT_EQ(f[0].severity, FindingSeverity::kWarning);
}

// o + hz against the network azimuth: quiet within the sigmas, a warning
// beyond 3.29 sigma naming the likely cause (200 gon: face II not reduced).
TEST(Plausibility, ReferenceTargetAgainstNetworkAzimuth) {
  ProcessResult r;
  StationResult st;
  st.name = "BOTTOM";
  st.orientation_rad = GonToRad(120.0);
  st.sigma_rad = MgonToRad(0.6);
  r.stations.push_back(st);
  ReferenceAzimuth ref{"BOTTOM", "P12", GonToRad(50.0), MgonToRad(0.15),
                       GonToRad(170.0) + MgonToRad(1.5), MgonToRad(0.3),
                       "campaign.yaml:14"};
  // 1.5 mgon against sigma sqrt(0.36 + 0.0225 + 0.09) = 0.69: z = 2.2.
  EXPECT_TRUE(CheckReferenceTargets({ref}, r).empty());
  // 5 mgon: z = 7.3, a warning at the reference's line.
  ref.azimuth_rad = GonToRad(170.0) + MgonToRad(5.0);
  std::vector<Finding> f = CheckReferenceTargets({ref}, r);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].check, "reference_target");
  EXPECT_EQ(f[0].severity, FindingSeverity::kWarning);
  EXPECT_EQ(f[0].station, "BOTTOM");
  EXPECT_EQ(f[0].where, "campaign.yaml:14");
  EXPECT_NE(f[0].message.find("meridian convergence"), std::string::npos);
  // The rescaled sigma counts: s0 = 8 makes 5 mgon agree (z = 1.0).
  r.sigma_scale = 8.0;
  EXPECT_TRUE(CheckReferenceTargets({ref}, r).empty());
  r.sigma_scale = 1.0;
  // Hz of face II not reduced: 200 gon off.
  ref.azimuth_rad = GonToRad(370.0);
  f = CheckReferenceTargets({ref}, r);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NE(f[0].message.find("face-II reading not reduced"), std::string::npos)
      << f[0].message;
  // A station that is not determined gives no test.
  r.stations[0].determined = false;
  EXPECT_TRUE(CheckReferenceTargets({ref}, r).empty());
}

}  // namespace
}  // namespace azt
