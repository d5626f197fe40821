// The docs/results.md keys of the `process` JSON and the readable report.
#include "estimator/report/process_report.h"

#include <memory>
#include <sstream>

#include <gtest/gtest.h>

#include "estimator/batch/problem.h"
#include "models/angle.h"

namespace azt {
namespace {

ProcessResult Sample() {
  ProcessResult r;
  r.method = Method::kEuler1d;
  SetResult s;
  s.name = "set01";
  s.ok = true;
  TransferResult t;
  t.set = "set01";
  t.from = "TOP";
  t.to = "BOTTOM";
  t.orientation_offset_rad = GonToRad(75.75309);
  t.sigma_rad = MgonToRad(1.9);
  s.transfers.push_back(t);
  r.transfers.push_back(t);
  r.sets.push_back(s);
  SetResult bad;
  bad.name = "set02";
  bad.error = "set02_tps.txt:4: reading outside every static period";
  r.sets.push_back(bad);
  r.failed_sets.push_back("set02");
  StationResult top;
  top.name = "TOP";
  top.known = true;
  top.orientation_rad = GonToRad(37.12345);
  StationResult bottom;
  bottom.name = "BOTTOM";
  bottom.orientation_rad = GonToRad(112.87654);
  bottom.sigma_rad = MgonToRad(1.9);
  StationResult lost;
  lost.name = "LOST";
  lost.determined = false;
  r.stations = {top, bottom, lost};
  return r;
}

TEST(ProcessReport, JsonHasSpecKeys) {
  const nlohmann::json j = ProcessResultToJson(Sample());
  EXPECT_EQ(j["method"], "euler1d");
  EXPECT_NEAR(j["stations"]["TOP"]["orientation_gon"].get<double>(), 37.12345,
              1e-9);
  EXPECT_EQ(j["stations"]["TOP"]["sigma_mgon"].get<double>(), 0.0);
  EXPECT_NEAR(j["stations"]["BOTTOM"]["sigma_mgon"].get<double>(), 1.9, 1e-9);
  EXPECT_TRUE(j["stations"]["LOST"]["orientation_gon"].is_null());
  ASSERT_EQ(j["transfers"].size(), 1u);
  const nlohmann::json& t = j["transfers"][0];
  EXPECT_EQ(t["set"], "set01");
  EXPECT_EQ(t["from"], "TOP");
  EXPECT_EQ(t["to"], "BOTTOM");
  EXPECT_NEAR(t["orientation_offset_gon"].get<double>(), 75.75309, 1e-9);
  EXPECT_NEAR(t["sigma_mgon"].get<double>(), 1.9, 1e-9);
  EXPECT_EQ(j["failed_sets"][0], "set02");
  EXPECT_EQ(j["sets"][1]["ok"], false);
}

TEST(ProcessReport, TextNamesFailuresAndStations) {
  std::ostringstream out;
  WriteProcessReport(Sample(), out);
  const std::string s = out.str();
  EXPECT_NE(s.find("set02_tps.txt:4: reading outside"), std::string::npos);
  EXPECT_NE(s.find("TOP -> BOTTOM"), std::string::npos);
  EXPECT_NE(s.find("75.75309 gon"), std::string::npos);
  EXPECT_NE(s.find("fixed datum"), std::string::npos);
  EXPECT_NE(s.find("LOST: not determined"), std::string::npos);
  EXPECT_NE(s.find("FAILED sets: set02"), std::string::npos);
}

// The answer first: status, then the summary (stations, transfers per
// direction, the batch tests with every removed reading named by its file,
// line and time), then the details per set, then the settings.
TEST(ProcessReport, SummaryBeforeDetailsAndReadingsByFileLine) {
  ProcessResult r = Sample();
  r.method = Method::kBatch;
  auto b = std::make_shared<batch::BatchResult>();
  batch::Outlier o;
  o.set = "set01";
  o.station = "BOTTOM";
  o.observation = 6;  // the 7th reading of the set: not what a user looks for
  o.source_file = "set01_tps.txt";
  o.source_line = 5;
  o.time_s = 612.4;
  o.w = 5.12;
  o.residual_rad = MgonToRad(4.8);
  o.iteration = 1;
  b->outliers.push_back(o);
  batch::AcDiagnostic d;
  d.set = "set01";
  d.station = "TOP";
  d.source_file = "set01_tps.txt";
  d.source_line = 2;
  d.time_s = 35.5;
  d.w = -0.9;
  d.redundancy = 0.83;
  d.mdb_rad = MgonToRad(2.26);
  b->ac.push_back(d);
  r.batch = b;
  r.settings.push_back({"method", "batch"});
  std::ostringstream out;
  WriteProcessReport(r, out);
  const std::string s = out.str();
  const std::size_t status = s.find("status:");
  const std::size_t summary = s.find("== summary ==");
  const std::size_t stations = s.find("BOTTOM: 112.87654 gon");
  const std::size_t tests = s.find("global test:");
  const std::size_t removed = s.find(
      "round 1: set set01, BOTTOM at set01_tps.txt:5, t = 612.40 s: w = 5.12");
  const std::size_t details = s.find("== details per set ==");
  const std::size_t set01 = s.find("set set01: ");
  const std::size_t largest = s.find(
      "set set01, TOP at set01_tps.txt:2, t = 35.50 s: w = -0.90, r = 0.83");
  const std::size_t settings = s.find("settings:");
  for (std::size_t p : {status, summary, stations, tests, removed, details,
                        set01, largest, settings}) {
    ASSERT_NE(p, std::string::npos) << s;
  }
  EXPECT_LT(status, summary);
  EXPECT_LT(summary, stations);
  EXPECT_LT(stations, tests);
  EXPECT_LT(tests, removed);
  EXPECT_LT(removed, details);
  EXPECT_LT(details, set01);
  EXPECT_LT(set01, largest);
  EXPECT_LT(largest, settings);
  EXPECT_EQ(s.find("reading 7"), std::string::npos) << s;
  const nlohmann::json j = ProcessResultToJson(r);
  const nlohmann::json& jo = j.at("outliers").at(0);
  EXPECT_EQ(jo.at("file"), "set01_tps.txt");
  EXPECT_EQ(jo.at("line"), 5);
  EXPECT_NEAR(jo.at("time_s").get<double>(), 612.4, 1e-12);
}

// --units deg: the same numbers in degrees and arc seconds
// (75.75309 gon = 68.177781 deg; 1.9 mgon = 6.156 arcsec).
TEST(ProcessReport, TextInDegrees) {
  std::ostringstream out;
  WriteProcessReport(Sample(), out, ReportUnits::kDeg);
  const std::string s = out.str();
  EXPECT_NE(s.find("offset 68.177781 deg"), std::string::npos) << s;
  EXPECT_NE(s.find("sigma 6.16 arcsec"), std::string::npos) << s;
  EXPECT_NE(s.find("BOTTOM: 101.588886 deg +- 6.16 arcsec"), std::string::npos)
      << s;
  EXPECT_EQ(s.find("gon"), std::string::npos) << s;
  std::ostringstream gon;
  WriteProcessReport(Sample(), gon, ReportUnits::kGon);
  EXPECT_NE(gon.str().find("offset 75.75309 gon  sigma 1.90 mgon"),
            std::string::npos)
      << gon.str();
}

TEST(ProcessReport, ParseUnits) {
  ReportUnits u = ReportUnits::kGon;
  EXPECT_TRUE(ParseReportUnits("deg", &u));
  EXPECT_EQ(u, ReportUnits::kDeg);
  EXPECT_TRUE(ParseReportUnits("gon", &u));
  EXPECT_EQ(u, ReportUnits::kGon);
  EXPECT_FALSE(ParseReportUnits("rad", &u));
  EXPECT_FALSE(ParseReportUnits("", &u));
  EXPECT_NEAR(AngleFormat(ReportUnits::kDeg).Small(MgonToRad(1.0)), 3.24,
              1e-12);
  EXPECT_NEAR(AngleFormat(ReportUnits::kGon).Small(MgonToRad(1.0)), 1.0, 1e-12);
}

}  // namespace
}  // namespace azt
