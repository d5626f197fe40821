// A surveyor's own campaign, written by hand the way docs/campaign.md and
// docs/formats.md describe it, processed end to end: the simulator gives
// the IMU logs and the true readings; the test writes the TPS files itself
// (GSI-16 for set01, TPS text for set02, both on a TPS clock one hour ahead
// of the IMU's, tps_time_offset_s: -3600), a malformed reading in set02
// that the campaign excludes by file:line, set03 excluded as a whole, and
// set02's IMU log cut mid-row as by a power cut.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "estimator/campaign_processing.h"
#include "models/angle.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "tests/test_util.h"

namespace azt {
namespace {

// The TPS clock runs one hour ahead of the IMU's: TPS = IMU + 3600 s.
constexpr double kTpsAheadS = 3600.0;

std::string Fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

// A GSI-16 word: WI (2 or 3 digits), information up to position 6 (unit
// code last), sign, 16 data digits.
std::string GsiWord(const std::string& wi_and_info, long long data) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%s%c%016lld", wi_and_info.c_str(),
                data < 0 ? '-' : '+', data < 0 ? -data : data);
  return buf;
}

// Face as taken: face-II readings back to their raw circle values.
void RawAngles(const TpsReading& r, double* hz_gon, double* v_gon) {
  *hz_gon = RadToGon(r.hz_rad);
  *v_gon = RadToGon(r.v_rad);
  if (r.face == 2) {
    *hz_gon = std::fmod(*hz_gon + 200.0, 400.0);
    *v_gon = 400.0 - *v_gon;
  }
}

void WriteGsi(const std::string& path, const std::vector<TpsReading>& rs,
              const std::string& station) {
  std::ofstream out(path);
  out << "# GSI-16 of station " << station << ", TPS clock (UTC+1)\n";
  int point = 1;
  for (const TpsReading& r : rs) {
    if (r.station != station) continue;
    double hz_gon = 0.0, v_gon = 0.0;
    RawAngles(r, &hz_gon, &v_gon);
    const long long tod_s = std::llround(r.time_s + kTpsAheadS);
    const long long hhmmss =
        (tod_s / 3600) * 10000 + (tod_s / 60 % 60) * 100 + tod_s % 60;
    char point_info[8];
    std::snprintf(point_info, sizeof(point_info), "11%04d", point++ % 10000);
    out << "*" << GsiWord(point_info, 0)
        << " " << GsiWord("21.022", std::llround(hz_gon * 1e5)) << " "
        << GsiWord("22.022", std::llround(v_gon * 1e5)) << " "
        << GsiWord("560.00", hhmmss) << "\n";
  }
}

// Returns the 1-based line of the reading that was written malformed.
int WriteTpsText(const std::string& path, const std::vector<TpsReading>& rs,
                 std::size_t malformed) {
  std::ofstream out(path);
  out << "# station  time_s   hz_gon      v_gon      face\n";
  int line = 1, bad_line = 0;
  for (std::size_t k = 0; k < rs.size(); ++k) {
    double hz_gon = 0.0, v_gon = 0.0;
    RawAngles(rs[k], &hz_gon, &v_gon);
    std::string hz = Fixed(hz_gon, 5);
    ++line;
    if (k == malformed) {
      hz[hz.find('.')] = ',';  // a decimal comma: the reader would refuse it
      bad_line = line;
    }
    out << rs[k].station << "  " << Fixed(rs[k].time_s + kTpsAheadS, 2)
        << "  " << hz << "  " << Fixed(v_gon, 5) << "  " << rs[k].face
        << "\n";
  }
  return bad_line;
}

struct FieldFiles {
  std::string dir;
  double bottom_truth_gon = 0.0;
  int bad_line = 0;
  std::vector<double> set02_times_s;  // IMU time of set02's readings
};

FieldFiles WriteFieldCampaign(const std::string& dir, bool with_offset) {
  const Scenario s = LoadScenario(std::string(AZT_SOURCE_DIR) +
                                  "/examples/scenarios/vertical_shaft.yaml");
  SimulationOptions opt;
  opt.out_dir = dir;
  opt.sets = 3;
  const SimulationResult r = Simulate(s, opt);
  FieldFiles f;
  f.dir = dir;
  for (const ScenarioStation& st : s.stations)
    if (st.name == "BOTTOM") f.bottom_truth_gon = RadToGon(st.orientation_rad);
  WriteGsi(dir + "/top1.gsi", r.sets[0].readings, "TOP");
  WriteGsi(dir + "/bottom1.gsi", r.sets[0].readings, "BOTTOM");
  f.bad_line = WriteTpsText(dir + "/tps2.txt", r.sets[1].readings, 2);
  for (const TpsReading& rd : r.sets[1].readings)
    f.set02_times_s.push_back(rd.time_s);
  // A power cut: the last row of set02's log ends mid-row.
  {
    std::ofstream log(dir + "/" + r.sets[1].imu_file, std::ios::app);
    log << "270.004000,1,0.0013";
  }
  std::ofstream c(dir + "/field.yaml");
  c << "name: shaft by hand\n"
       "site: {latitude_deg: 47.408, longitude_deg: 8.507, height_m: 560}\n"
       "imu:\n"
       "  arw_deg_per_h_per_sqrt_hz: 0.55\n"
       "  bias_instability_deg_per_h: 0.025\n"
       "  bias_correlation_time_s: 1000\n"
       "  bias_offset_deg_per_h: 2.0\n"
       "tps: {ac_sigma_mgon: 0.5}\n"
       "imu_to_gap1_offset_gon: 100.4321\n"
       "imu_to_gap1_tilt_mgon: 0.0\n"
       "stations:\n"
       "  TOP: {orientation_gon: 37.12345, sigma_mgon: 0.0}\n"
       "  BOTTOM: {}\n"
       "sets:\n"
       "  - name: set01\n"
       "    imu: " << r.sets[0].imu_file << "\n"
       "    tps: [{file: top1.gsi, station: TOP}, {file: bottom1.gsi, station: "
       "BOTTOM}]\n"
    << (with_offset ? "    tps_time_offset_s: -3600\n" : "")
    << "  - name: set02\n"
       "    imu: " << r.sets[1].imu_file << "\n"
       "    tps: tps2.txt\n"
    << (with_offset ? "    tps_time_offset_s: -3600\n" : "")
    << "  - {name: set03, imu: " << r.sets[2].imu_file
    << ", tps: " << r.sets[2].tps_file << "}\n"
       "exclude:\n"
       "  - {reading: tps2.txt:" << f.bad_line
    << ", reason: Hz written with a decimal comma}\n"
       "  - {set: set03, reason: tripod knocked during the ride}\n";
  return f;
}

std::optional<Finding> FindFinding(const ProcessResult& r,
                                   const std::string& check,
                                   const std::string& set) {
  for (const Finding& f : r.AllFindings()) {
    if (f.check == check && f.set == set) return f;
  }
  return std::nullopt;
}

TEST(FieldCampaign, HandWrittenCampaignProcessesEndToEnd) {
  const FieldFiles f = WriteFieldCampaign(test::TempDir(), true);
  CampaignProcessOptions options;
  const ProcessResult r = ProcessCampaignFile(f.dir + "/field.yaml", options);
  EXPECT_EQ(r.method, Method::kBatch);  // the default without processing.method
  ASSERT_EQ(r.sets.size(), 2u);  // set03 is excluded: not read
  for (const SetResult& s : r.sets) EXPECT_TRUE(s.ok) << s.name << s.error;
  ASSERT_TRUE(r.failed_sets.empty());

  // The exclusions are notes with the user's reason.
  const std::optional<Finding> set03 = FindFinding(r, "excluded", "set03");
  ASSERT_TRUE(set03.has_value());
  EXPECT_EQ(set03->severity, FindingSeverity::kNote);
  EXPECT_NE(set03->message.find("tripod knocked during the ride"),
            std::string::npos);
  const std::optional<Finding> reading = FindFinding(r, "excluded", "set02");
  ASSERT_TRUE(reading.has_value());
  EXPECT_EQ(reading->where, "tps2.txt:" + std::to_string(f.bad_line));
  EXPECT_NE(reading->message.find("decimal comma"), std::string::npos);
  // The truncated last row: a warning naming its line, the log used.
  const std::optional<Finding> cut = FindFinding(r, "truncated_row", "set02");
  ASSERT_TRUE(cut.has_value());
  EXPECT_EQ(cut->severity, FindingSeverity::kWarning);
  EXPECT_NE(cut->where.find("set02_imu.csv:"), std::string::npos);

  // Every reading but the excluded one is used: set01 from GSI, set02 text.
  int readings = 0;
  for (const SetResult& s : r.sets)
    for (const StaticPeriodReport& p : s.static_periods) readings += p.readings;
  // The scenario: 4 readings in each of 3 rests per set.
  EXPECT_EQ(readings, 2 * 12 - 1);

  // The transfer result is the truth within its sigma (two sets, 1 mgon
  // GSI rounding of the times is far below the rests' margins).
  bool found = false;
  for (const StationResult& st : r.stations) {
    if (st.name != "BOTTOM") continue;
    found = true;
    const double error_mgon =
        1e3 * (RadToGon(st.orientation_rad) - f.bottom_truth_gon);
    const double sigma_mgon = RadToMgon(st.sigma_rad);
    EXPECT_GT(sigma_mgon, 0.0);
    EXPECT_LT(std::fabs(error_mgon), 4.0 * sigma_mgon)
        << "error " << error_mgon << " mgon, sigma " << sigma_mgon;
  }
  EXPECT_TRUE(found);
}

TEST(FieldCampaign, ForgottenClockOffsetIsProposed) {
  const FieldFiles f = WriteFieldCampaign(test::TempDir(), false);
  CampaignProcessOptions options;
  const ProcessResult r = ProcessCampaignFile(f.dir + "/field.yaml", options);
  ASSERT_EQ(r.sets.size(), 2u);
  for (const SetResult& s : r.sets) {
    EXPECT_FALSE(s.ok);
    // The message names the file and line, that no offset was set, and
    // proposes the one that places every reading at rest.
    EXPECT_NE(s.error.find("no tps_time_offset_s set"), std::string::npos)
        << s.error;
    EXPECT_NE(s.error.find("tps_time_offset_s: -3600.0"), std::string::npos)
        << s.error;
  }
  EXPECT_NE(r.sets[0].error.find("top1.gsi:"), std::string::npos);
  EXPECT_NE(r.sets[1].error.find("tps2.txt:"), std::string::npos);
}

// A station's readings in a set and a span of a log, excluded: the readings
// are dropped (the report says how many), the span is no longer rest.
TEST(FieldCampaign, StationAndLogSpanExclusionsAreApplied) {
  const FieldFiles f = WriteFieldCampaign(test::TempDir(), true);
  // 40 s into the first 70 s rest of set02: what is left of it (about
  // 30 s) is still longer than the 10 s alignment minimum.
  constexpr double kSpanEndS = 40.0;
  {
    std::ofstream c(f.dir + "/field.yaml", std::ios::app);
    c << "  - {set: set01, station: BOTTOM, reason: prism fogged}\n"
         "  - {set: set02, imu_time_s: [0, " << kSpanEndS
      << "], reason: someone leaned on the platform}\n";
  }
  int in_span = 0;
  for (std::size_t k = 0; k < f.set02_times_s.size(); ++k) {
    // The malformed reading (index 2) is excluded by its line already.
    if (k != 2 && f.set02_times_s[k] <= kSpanEndS) ++in_span;
  }
  ASSERT_GT(in_span, 0);  // the span must drop something to be a test
  CampaignProcessOptions options;
  const ProcessResult r = ProcessCampaignFile(f.dir + "/field.yaml", options);
  ASSERT_EQ(r.sets.size(), 2u);
  for (const SetResult& s : r.sets) ASSERT_TRUE(s.ok) << s.name << s.error;
  bool station_note = false, span_note = false;
  for (const Finding& x : r.AllFindings()) {
    if (x.check != "excluded") continue;
    if (x.set == "set01" && x.station == "BOTTOM") {
      station_note = true;
      EXPECT_NE(x.message.find("prism fogged; 4 reading(s) dropped"),
                std::string::npos)
          << x.message;
    }
    if (x.set == "set02" && x.message.find("leaned") != std::string::npos) {
      span_note = true;
      EXPECT_NE(x.message.find(std::to_string(in_span) + " reading(s) dropped"),
                std::string::npos)
          << x.message;
    }
  }
  EXPECT_TRUE(station_note);
  EXPECT_TRUE(span_note);
  // set01: no BOTTOM reading is used.
  for (const StaticPeriodReport& p : r.sets[0].static_periods)
    for (const std::string& st : p.stations) EXPECT_NE(st, "BOTTOM");
  // set02: the first rest starts after the span.
  ASSERT_FALSE(r.sets[1].static_periods.empty());
  EXPECT_GT(r.sets[1].static_periods[0].t0_s, kSpanEndS);
  int readings = 0;
  for (const StaticPeriodReport& p : r.sets[1].static_periods)
    readings += p.readings;
  EXPECT_EQ(readings, 12 - 1 - in_span);
}

}  // namespace
}  // namespace azt
