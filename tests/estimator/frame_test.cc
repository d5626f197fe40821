// Declared frames (issue 15, item 1; estimator/frame.h): grid convergence
// from GeographicLib's transverse Mercator against the meridian
// convergence, grid coordinates back and forth, the Laplace correction,
// and the tunnel portal (500 m east-west at 47 deg) with a grid datum:
// the exported grid bearing of INSIDE equals the truth in grid, and
// without the frame correction it is off by the 5.3 mgon of the meridians'
// convergence. The Monte Carlo (FrameLong.*, label long) runs
// AZT_FRAME_MC_RUNS runs (default 10; measured once with 400: with the
// frame mean -0.094 SD 1.285 mgon, sigma 1.294, 399 within 3 sigma;
// without mean -5.436 mgon).
#include "estimator/frame.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "estimator/report/batch_report.h"
#include "estimator/batch/problem.h"
#include "estimator/campaign_processing.h"
#include "estimator/report/network_export.h"
#include "io/atomic_file.h"
#include "models/angle.h"
#include "models/earth.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "tests/sim_campaign.h"
#include "tests/test_util.h"

namespace azt {
namespace {

FrameSpec Utm32() {
  FrameSpec f;
  f.type = FrameSpec::Type::kGrid;
  f.projection = true;
  f.utm_zone = 32;
  f.central_meridian_deg = 9.0;
  f.scale = 0.9996;
  f.false_easting_m = 500000.0;
  return f;
}

// A campaign spec with the stations at the given positions.
Campaign WithStations(const FrameSpec& f,
                      const std::map<std::string, GeodeticPosition>& pos) {
  Campaign c;
  c.frame = f;
  for (const auto& [name, p] : pos) {
    StationSpec s;
    s.name = name;
    StationPositionSpec q;
    q.geodetic = true;
    q.latitude_deg = RadToDeg(p.latitude_rad);
    q.longitude_deg = RadToDeg(p.longitude_rad);
    q.height_m = p.height_m;
    s.position = q;
    c.stations.push_back(s);
  }
  return c;
}

const GeodeticPosition kPortal{DegToRad(47.0), DegToRad(8.5), 500.0};

TEST(Frame, GridConvergenceIsTheMeridianConvergence) {
  const GeodeticPosition inside =
      LocalEnuToGeodetic(kPortal, Eigen::Vector3d(-500.0, 0.0, 2.0));
  const std::map<std::string, GeodeticPosition> pos = {{"PORTAL", kPortal},
                                                       {"INSIDE", inside}};
  const FrameInfo f = BuildFrame(WithStations(Utm32(), pos), pos, kPortal);
  ASSERT_EQ(f.stations.size(), 2u);
  for (const StationFrame& s : f.stations) {
    // gamma ~ (lambda - lambda0) sin(phi) (+ a 1e-4 relative term here).
    const double approx = (s.position.longitude_rad - DegToRad(9.0)) *
                          std::sin(s.position.latitude_rad);
    EXPECT_NEAR(s.convergence_rad / approx, 1.0, 2e-3) << s.station;
    EXPECT_EQ(s.offset_rad, -s.convergence_rad);
    EXPECT_TRUE(s.has_grid);
    // The arc-to-chord bound: E' = 38 km, a 1 km sight: ~0.03 mgon.
    EXPECT_GT(RadToMgon(s.arc_to_chord_1km_rad), 0.02);
    EXPECT_LT(RadToMgon(s.arc_to_chord_1km_rad), 0.04);
  }
  // 500 m east-west at 47 deg: the 5.3 mgon of the issue.
  const double d_mgon =
      RadToMgon(f.OffsetRad("INSIDE") - f.OffsetRad("PORTAL"));
  std::printf("grid offset INSIDE - PORTAL %.4f mgon\n", d_mgon);
  EXPECT_NEAR(d_mgon, 5.34, 0.02);
  EXPECT_NE(f.Description().find("UTM zone 32 north"), std::string::npos);
  EXPECT_NE(f.StationLines()[0].find("convergence"), std::string::npos);
}

TEST(Frame, GridCoordinatesRoundTrip) {
  FrameSpec tm = Utm32();
  tm.utm_zone = 0;
  tm.central_meridian_deg = 7.4386;
  tm.scale = 1.0;
  tm.false_easting_m = 600000.0;
  tm.false_northing_m = 200000.0;
  for (const FrameSpec& f : {Utm32(), tm}) {
    double e = 0.0, n = 0.0, gamma = 0.0, k = 0.0;
    GeodeticToGrid(f, kPortal, &e, &n, &gamma, &k);
    const GeodeticPosition back = GridToGeodetic(f, e, n, 500.0);
    EXPECT_NEAR(back.latitude_rad, kPortal.latitude_rad, 1e-13);
    EXPECT_NEAR(back.longitude_rad, kPortal.longitude_rad, 1e-13);
    EXPECT_EQ(back.height_m, 500.0);
  }
  // UTM 32 of 47 N 8.5 E: easting west of the central meridian.
  double e = 0.0, n = 0.0, gamma = 0.0, k = 0.0;
  GeodeticToGrid(Utm32(), kPortal, &e, &n, &gamma, &k);
  EXPECT_NEAR(e, 500000.0 - 38000.0, 200.0);
  EXPECT_LT(gamma, 0.0);
  EXPECT_NEAR(k, 0.9996 * (1 + 38e3 * 38e3 / (2 * 6.38e6 * 6.38e6)), 1e-6);
}

TEST(Frame, AstronomicLaplaceAndPerStationConvergence) {
  const std::map<std::string, GeodeticPosition> pos = {{"A", kPortal}};
  FrameSpec astro;
  astro.type = FrameSpec::Type::kAstronomic;
  Campaign c = WithStations(astro, pos);
  c.stations[0].deflection_eta_arcsec = 10.0;
  const FrameInfo a = BuildFrame(c, pos, kPortal);
  // A_astro - A_geod = eta tan(phi) = 10" tan 47 = 10.72" = 3.31 mgon.
  EXPECT_NEAR(RadToMgon(a.OffsetRad("A")),
              RadToMgon(DegToRad(10.0 / 3600.0)) * std::tan(DegToRad(47.0)),
              1e-9);
  EXPECT_NEAR(RadToMgon(a.OffsetRad("A")), 3.31, 0.01);
  FrameSpec grid;
  grid.type = FrameSpec::Type::kGrid;
  Campaign g = WithStations(grid, pos);
  g.stations[0].grid_convergence_gon = -0.25;
  const FrameInfo gi = BuildFrame(g, pos, kPortal);
  EXPECT_NEAR(RadToGon(gi.OffsetRad("A")), 0.25, 1e-12);
  EXPECT_NE(gi.StationLines()[0].find("s (|E'| + s/3)"), std::string::npos);
  FrameSpec geo;
  geo.type = FrameSpec::Type::kGeodetic;
  EXPECT_EQ(BuildFrame(WithStations(geo, pos), pos, kPortal).OffsetRad("A"),
            0.0);
  EXPECT_EQ(BuildFrame(Campaign(), pos, kPortal).stations.size(), 0u);
}

TEST(Frame, ResultToFrameShiftsOrientationsAndTransfers) {
  const std::map<std::string, GeodeticPosition> pos = {{"A", kPortal},
                                                       {"B", kPortal}};
  FrameSpec grid;
  grid.type = FrameSpec::Type::kGrid;
  Campaign c = WithStations(grid, pos);
  c.stations[0].grid_convergence_gon = 0.001;  // A: 1 mgon
  c.stations[1].grid_convergence_gon = 0.004;  // B: 4 mgon
  const FrameInfo f = BuildFrame(c, pos, kPortal);
  ProcessResult r;
  StationResult s;
  s.name = "B";
  s.orientation_rad = GonToRad(100.0);
  r.stations = {s};
  TransferResult t;
  t.from = "A";
  t.to = "B";
  t.orientation_offset_rad = GonToRad(10.0);
  r.transfers = {t};
  SetResult sr;
  sr.transfers = {t};
  r.sets = {sr};
  DirectionSummary d;
  d.from = "A";
  d.to = "B";
  d.mean_rad = GonToRad(10.0);
  r.summary = {d};
  auto b = std::make_shared<batch::BatchResult>();
  batch::StationEstimate bs;
  bs.name = "B";
  bs.orientation_rad = GonToRad(100.0);
  b->stations = {bs};
  batch::TransferEstimate bt;
  bt.from = "A";
  bt.to = "B";
  bt.orientation_offset_rad = GonToRad(10.0);
  b->transfers = {bt};
  r.batch = b;
  ResultToFrame(f, &r);
  EXPECT_NEAR(RadToGon(r.stations[0].orientation_rad), 99.996, 1e-12);
  EXPECT_NEAR(RadToGon(r.transfers[0].orientation_offset_rad), 9.997, 1e-12);
  EXPECT_NEAR(RadToGon(r.sets[0].transfers[0].orientation_offset_rad), 9.997,
              1e-12);
  EXPECT_NEAR(RadToGon(r.summary[0].mean_rad), 9.997, 1e-12);
  EXPECT_NEAR(RadToGon(r.batch->stations[0].orientation_rad), 99.996, 1e-12);
  EXPECT_NEAR(RadToGon(r.batch->transfers[0].orientation_offset_rad), 9.997,
              1e-12);
  // The input batch result is not changed (results are shared).
  EXPECT_EQ(b->stations[0].orientation_rad, GonToRad(100.0));
}

// ---- The tunnel portal with a grid datum ----

struct TunnelRun {
  double err_mgon = 0.0;      // exported grid bearing - grid truth
  double sigma_mgon = 0.0;    // its exported sigma
  double err_raw_mgon = 0.0;  // without the frame correction
};

// One simulated set; PORTAL's datum given as a grid bearing (UTM 32);
// INSIDE's exported orientation against its true grid bearing, with the
// frame correction (as azt process applies it) and without (the grid
// datum used as if it referred to each station's own north).
TunnelRun RunTunnel(std::uint64_t seed, bool noise_free) {
  Scenario sc = test::ExampleScenario("tunnel_portal.yaml");
  if (noise_free) {
    sc.imu.errors = ImuErrorSwitches{false, false, false, false,
                                     false, false, false, false};
    sc.ac_sigma_rad = 0.0;
  }
  SimulationOptions so;
  so.write_files = false;
  so.keep_samples = true;
  so.sets = 1;
  so.seed = seed;
  SimulationResult sim = Simulate(sc, so);
  CampaignData cd = test::SimulationToCampaign(sc, &sim);
  if (!(cd.ac_sigma_rad > 0.0)) cd.ac_sigma_rad = MgonToRad(0.5);
  std::map<std::string, GeodeticPosition> pos;
  for (const ScenarioStation& st : sc.stations) {
    const auto it = sim.station_enu_m.find(st.name);
    pos[st.name] = it == sim.station_enu_m.end()
                       ? sc.site
                       : LocalEnuToGeodetic(sc.site, it->second);
  }
  cd.station_positions = pos;
  const FrameInfo frame = BuildFrame(WithStations(Utm32(), pos), pos, sc.site);
  double truth_geod_inside = 0.0;
  for (const ScenarioStation& st : sc.stations)
    if (st.name == "INSIDE") truth_geod_inside = st.orientation_rad;
  const double truth_grid_inside =
      truth_geod_inside + frame.OffsetRad("INSIDE");
  // The campaign's datum: PORTAL's true orientation as a grid bearing.
  StationPrior* portal = nullptr;
  for (StationPrior& p : cd.stations)
    if (p.name == "PORTAL") portal = &p;
  EXPECT_TRUE(portal && portal->known);
  const double portal_grid =
      portal->orientation_rad + frame.OffsetRad("PORTAL");
  batch::BatchOptions bo;
  bo.data_snooping = false;
  auto inside_export = [&](const CampaignData& c, const FrameInfo& f) {
    const batch::BatchResult br = batch::RunBatch(c, bo);
    ProcessResult pr = batch::BatchToProcessResult(c, br);
    pr.batch = std::make_shared<batch::BatchResult>(br);
    ResultToFrame(f, &pr);
    const NetworkExport ex = BuildNetworkExport(*pr.batch, "tunnel");
    for (const ExportParameter& p : ex.parameters)
      if (p.station == "INSIDE") return p;
    ADD_FAILURE() << "INSIDE not exported";
    return ExportParameter();
  };
  TunnelRun run;
  // With the frame: the grid datum into geodetic (as LoadCampaignData).
  portal->orientation_rad = portal_grid - frame.OffsetRad("PORTAL");
  const ExportParameter with = inside_export(cd, frame);
  run.err_mgon =
      RadToMgon(AngleDifferenceRad(with.value_rad, truth_grid_inside));
  run.sigma_mgon = RadToMgon(with.sigma_rad);
  // Without: the grid bearing taken as PORTAL's own north, no conversion.
  portal->orientation_rad = portal_grid;
  const ExportParameter raw = inside_export(cd, FrameInfo());
  run.err_raw_mgon =
      RadToMgon(AngleDifferenceRad(raw.value_rad, truth_grid_inside));
  return run;
}

TEST(FrameTunnel, GridDatumNoiseFree) {
  const TunnelRun r = RunTunnel(1, true);
  std::printf(
      "tunnel portal noise-free, grid datum (UTM 32): INSIDE grid "
      "bearing error %.4f mgon with the frame, %.4f mgon without\n",
      r.err_mgon, r.err_raw_mgon);
  EXPECT_LT(std::abs(r.err_mgon), 0.05);
  EXPECT_NEAR(std::abs(r.err_raw_mgon), 5.34, 0.1);
}

// The campaign file path: `frame` with a UTM zone, PORTAL's datum as a
// grid bearing, INSIDE placed by its UTM easting/northing; azt's result
// for INSIDE is its true grid bearing (noise-free) and the settings name
// the frame.
TEST(FrameTunnel, GridDatumThroughCampaignFiles) {
  Scenario sc = test::ExampleScenario("tunnel_portal.yaml");
  sc.imu.errors =
      ImuErrorSwitches{false, false, false, false, false, false, false, false};
  sc.ac_sigma_rad = MgonToRad(1e-3);
  SimulationOptions so;
  so.sets = 1;
  so.out_dir = test::TempDir() + "/tunnel_grid";
  const SimulationResult r = Simulate(sc, so);
  const GeodeticPosition inside =
      LocalEnuToGeodetic(sc.site, r.station_enu_m.at("INSIDE"));
  const std::map<std::string, GeodeticPosition> pos = {{"PORTAL", sc.site},
                                                       {"INSIDE", inside}};
  const FrameInfo frame = BuildFrame(WithStations(Utm32(), pos), pos, sc.site);
  double e = 0.0, n = 0.0, gamma = 0.0, k = 0.0;
  GeodeticToGrid(Utm32(), inside, &e, &n, &gamma, &k);
  double o_portal = 0.0, o_inside = 0.0;
  for (const ScenarioStation& st : sc.stations) {
    if (st.name == "PORTAL") o_portal = st.orientation_rad;
    if (st.name == "INSIDE") o_inside = st.orientation_rad;
  }
  std::string yaml = r.campaign_yaml;
  // Replaces the whole line "  NAME: {...}" of a station in the campaign.
  auto replace_station_line = [&yaml](const std::string& name,
                                      const std::string& line) {
    const std::size_t at = yaml.find("  " + name + ": {");
    if (at == std::string::npos) return false;
    const std::size_t end = yaml.find('\n', at);
    if (end == std::string::npos) return false;
    yaml.replace(at, end + 1 - at, line);
    return true;
  };
  char buf[400];
  std::snprintf(buf, sizeof(buf),
                "  PORTAL: {orientation_gon: %.9f, position: {east_m: 0}}\n",
                RadToGon(WrapRad0To2Pi(o_portal + frame.OffsetRad("PORTAL"))));
  ASSERT_TRUE(replace_station_line("PORTAL", buf)) << yaml;
  std::snprintf(buf, sizeof(buf),
                "  INSIDE: {position: {easting_m: %.4f, northing_m: %.4f, "
                "height_m: %.4f}}\nframe: {type: grid, projection: "
                "{utm_zone: 32}}\n",
                e, n, inside.height_m);
  ASSERT_TRUE(replace_station_line("INSIDE", buf)) << yaml;
  // The rests as the scenario defines them (see batch_drift_oracle_test).
  const std::string auto_line = "  static_intervals: auto\n";
  ASSERT_NE(yaml.find(auto_line), std::string::npos);
  yaml.replace(yaml.find(auto_line), auto_line.size(),
               "  static_intervals: [[0, 90], [196, 284], [390, 480]]\n");
  WriteFileAtomically(so.out_dir + "/campaign.yaml", yaml);
  CampaignProcessOptions po;
  po.method = Method::kBatch;
  const ProcessResult pr =
      ProcessCampaignFile(so.out_dir + "/campaign.yaml", po);
  for (const SetResult& sr : pr.sets) ASSERT_TRUE(sr.ok) << sr.error;
  bool found = false;
  for (const StationResult& st : pr.stations) {
    if (st.name != "INSIDE") continue;
    found = true;
    const double err = RadToMgon(AngleDifferenceRad(
        st.orientation_rad, o_inside + frame.OffsetRad("INSIDE")));
    std::printf(
        "tunnel portal via files, grid datum: INSIDE grid bearing "
        "error %.4f mgon\n",
        err);
    EXPECT_LT(std::abs(err), 0.05);
  }
  EXPECT_TRUE(found);
  EXPECT_NE(pr.frame.find("UTM zone 32 north"), std::string::npos) << pr.frame;
  bool setting = false;
  for (const auto& kv : pr.settings) setting |= kv.first == "frame INSIDE";
  EXPECT_TRUE(setting);
}

TEST(FrameLong, TunnelPortalGridMonteCarlo) {
  int runs = 10;
  if (const char* e = std::getenv("AZT_FRAME_MC_RUNS")) runs = std::atoi(e);
  ASSERT_GE(runs, 3);
  std::vector<double> err, raw, sigma;
  int within3 = 0;
  for (int k = 0; k < runs; ++k) {
    const TunnelRun r = RunTunnel(7100 + k, false);
    err.push_back(r.err_mgon);
    raw.push_back(r.err_raw_mgon);
    sigma.push_back(r.sigma_mgon);
    within3 += std::abs(r.err_mgon) <= 3.0 * r.sigma_mgon;
  }
  auto mean = [](const std::vector<double>& v) {
    double m = 0.0;
    for (double x : v) m += x / v.size();
    return m;
  };
  auto sd = [&](const std::vector<double>& v) {
    const double m = mean(v);
    double s = 0.0;
    for (double x : v) s += (x - m) * (x - m) / (v.size() - 1);
    return std::sqrt(s);
  };
  double rms_sigma = 0.0;
  for (double s : sigma) rms_sigma += s * s / sigma.size();
  rms_sigma = std::sqrt(rms_sigma);
  std::printf(
      "tunnel portal grid MC, %d runs: with the frame mean %.3f SD "
      "%.3f mgon (sigma %.3f), %d within 3 sigma; without mean %.3f "
      "SD %.3f mgon\n",
      runs, mean(err), sd(err), rms_sigma, within3, mean(raw), sd(raw));
  // Unbiased: the mean within 3 SD / sqrt(N); without the correction the
  // 5.3 mgon of the meridians' convergence.
  EXPECT_LT(std::abs(mean(err)), 3.0 * sd(err) / std::sqrt(runs));
  EXPECT_NEAR(std::abs(mean(raw)), 5.34, 3.0 * sd(raw) / std::sqrt(runs));
  // Within 3 sigma: all but 0.27 % expected; allow 1 % (at least 1 run).
  EXPECT_GE(within3, runs - std::max(1, runs / 100));
}

}  // namespace
}  // namespace azt
