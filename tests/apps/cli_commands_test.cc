// The command line end to end, in-process through the azt_cli library: the
// checks that were shell one-liners in tests/apps/CMakeLists.txt, one gtest
// case per former ctest name (registered under that name, apps.<name>, by
// azt_cli_check there). Inputs are written by make_test_files and by
// `azt simulate` into scratch folders of the build tree; tests that share
// files are ordered there by FIXTURES/DEPENDS as before.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "apps/azt/command.h"
#include "tests/apps/cli_run.h"

namespace azt {
namespace cli {
namespace {

namespace fs = std::filesystem;
using testing::CliRun;
using testing::ContainsEre;
using testing::ReadText;
using testing::RunCli;
using testing::WriteText;

const std::string kBin = AZT_TEST_BINARY_DIR;
const std::string kTurningTable =
    std::string(AZT_SOURCE_DIR) + "/examples/scenarios/turning_table_level.yaml";

std::string Dir(const std::string& sub) {
  fs::create_directories(kBin + "/" + sub);
  return kBin + "/" + sub;
}

// make_test_files KIND PATH (tests/apps/make_test_files.cc).
void MakeTestFile(const std::string& kind, const std::string& path) {
  const std::string cmd =
      std::string(AZT_MAKE_TEST_FILES) + " " + kind + " " + path;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

// The first value of `key` anywhere in the document (what a grep for
// "key": finds), or null.
const nlohmann::json* FindKey(const nlohmann::json& j, const std::string& key) {
  if (j.is_object()) {
    if (j.contains(key)) return &j[key];
    for (const auto& item : j.items()) {
      if (const nlohmann::json* v = FindKey(item.value(), key)) return v;
    }
  } else if (j.is_array()) {
    for (const nlohmann::json& v : j) {
      if (const nlohmann::json* found = FindKey(v, key)) return found;
    }
  }
  return nullptr;
}

nlohmann::json ReadJson(const std::string& path) {
  return nlohmann::json::parse(ReadText(path));
}

bool NonEmptyFile(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec) && fs::file_size(path, ec) > 0;
}

// The text with every line that starts with `prefix` replaced by `line`
// (sed 's/^PREFIX.*/LINE/').
std::string ReplaceLines(const std::string& text, const std::string& prefix,
                         const std::string& line) {
  std::istringstream in(text);
  std::string out, l;
  while (std::getline(in, l)) {
    out += (l.rfind(prefix, 0) == 0 ? line : l) + "\n";
  }
  return out;
}

// The text with `edit` applied to line `number` (1-based).
std::string EditLine(const std::string& text, int number,
                     const std::function<std::string(std::string)>& edit) {
  std::istringstream in(text);
  std::string out, l;
  for (int n = 1; std::getline(in, l); ++n) out += (n == number ? edit(l) : l) + "\n";
  return out;
}

// azt simulate of the level turning table into a fresh folder.
void SimulateTurningTable(const std::string& dir, int sets) {
  fs::remove_all(dir);
  const CliRun r = RunCli(
      {"simulate", kTurningTable, "--out", dir, "--sets", std::to_string(sets)});
  ASSERT_EQ(r.exit_status, kExitOk) << r.err;
}

// --- help and dispatch ----------------------------------------------------

TEST(Apps, help) {
  const CliRun r = RunCli({"--help"});
  EXPECT_EQ(r.exit_status, kExitOk);
  EXPECT_TRUE(ContainsEre(r.out, "commands:"));
}

TEST(Apps, help_defaults) {
  const CliRun r = RunCli({"help", "process"});
  EXPECT_NE(r.out.find("velocity_threshold_m_s (double, default '0.05')"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("00000000"), std::string::npos);
}

TEST(Apps, unknown_command) {
  EXPECT_NE(RunCli({"frobnicate"}).exit_status, kExitOk);
}

TEST(Apps, unknown_command_exit2) {
  EXPECT_EQ(RunCli({"frobnicate"}).exit_status, kExitUsage);
}

TEST(Apps, unknown_option_exit2) {
  EXPECT_EQ(RunCli({"version", "--bogus"}).exit_status, kExitUsage);
}

// --- azt inspect (issue 2) ------------------------------------------------

// 250 Hz, 270 s canonical CSV: 67 501 samples, 250 Hz, 270 s; JSON keys.
TEST(Apps, inspect_csv_250hz) {
  const std::string d = Dir("inspect");
  MakeTestFile("csv_250hz_270s", d + "/log.csv");
  fs::remove(d + "/log.json");
  const CliRun r =
      RunCli({"inspect", d + "/log.csv", "--json", d + "/log.json"});
  ASSERT_EQ(r.exit_status, kExitOk) << r.err;
  const nlohmann::json j = ReadJson(d + "/log.json");
  EXPECT_EQ(j["samples"], 67501);
  EXPECT_DOUBLE_EQ(j["rate_hz"].get<double>(), 250.0);
  EXPECT_DOUBLE_EQ(j["duration_s"].get<double>(), 270.0);
  EXPECT_EQ(j["static_periods_detected"], true);
  EXPECT_TRUE(ContainsEre(
      r.out,
      "samples: +67501.*rate: +250\\.000 Hz measured, 250\\.000 Hz "
      "nominal.*duration: +270\\.000 s.*mean rate: +x 2\\.063  y -4\\.125  z "
      "6\\.188 deg/h.*static periods: +1\n +0\\.000 \\.\\. 270\\.000 s"))
      << r.out;
}

// 100 format-A messages, one CRC flipped, one missing: 98 samples, 1 CRC
// error, 2 sequence gaps, 2 missing samples.
TEST(Apps, inspect_binary_a) {
  const std::string d = Dir("inspect");
  MakeTestFile("bin_a_100", d + "/log.bin");
  const CliRun r = RunCli(
      {"inspect", d + "/log.bin", "--rate_hz", "1000", "--json", d + "/bin.json"});
  ASSERT_EQ(r.exit_status, kExitOk) << r.err;
  const nlohmann::json j = ReadJson(d + "/bin.json");
  EXPECT_EQ(j["crc_errors"], 1);
  EXPECT_EQ(j["missing_samples"], 2);
  EXPECT_EQ(j["sequence_gaps"], 2);
  EXPECT_EQ(j["samples"], 98);
  EXPECT_TRUE(ContainsEre(r.out,
                          "samples: +98\n.*sequence gaps: +2 \\(2 missing "
                          "samples\\).*CRC errors: +1\n"))
      << r.out;
}

// Without a rate the messages are still counted (times unknown).
TEST(Apps, inspect_binary_a_no_rate) {
  const std::string d = Dir("inspect");
  MakeTestFile("bin_a_100", d + "/log2.bin");
  const CliRun r = RunCli({"inspect", d + "/log2.bin"});
  ASSERT_EQ(r.exit_status, kExitOk) << r.err;
  EXPECT_TRUE(ContainsEre(r.out, "samples: +98\n.*rate: +unknown Hz measured"))
      << r.out;
}

TEST(Apps, inspect_gsi16) {
  const std::string d = Dir("inspect");
  MakeTestFile("gsi16", d + "/top.gsi");
  const CliRun r = RunCli({"inspect", d + "/top.gsi", "--json", d + "/gsi.json"});
  ASSERT_EQ(r.exit_status, kExitOk) << r.err;
  const nlohmann::json j = ReadJson(d + "/gsi.json");
  EXPECT_EQ(j["readings"], 3);
  EXPECT_EQ(j["kind"], "tps");
  EXPECT_TRUE(ContainsEre(r.out,
                          "Leica GSI-16.*readings: +3\n.*top: 3 readings "
                          "\\(face I 2, face II 1\\), t = 36000\\.00 \\.\\. "
                          "36120\\.00 s"))
      << r.out;
}

TEST(Apps, inspect_tps) {
  const std::string d = Dir("inspect");
  MakeTestFile("tps", d + "/tps.txt");
  const CliRun r = RunCli({"inspect", d + "/tps.txt", "--json", d + "/tps.json"});
  ASSERT_EQ(r.exit_status, kExitOk) << r.err;
  const nlohmann::json j = ReadJson(d + "/tps.json");
  EXPECT_EQ(j["readings"], 5);
  EXPECT_EQ(j["stations"], nlohmann::json({"TOP", "BOTTOM"}));
  EXPECT_TRUE(ContainsEre(r.out,
                          "readings: +5\n.*TOP: 2 readings \\(face I 1, face "
                          "II 1\\).*BOTTOM: 3 readings \\(face I 2, face II "
                          "1\\)"))
      << r.out;
}

// A broken row at line 2001: exit 1, the message names file and line, and
// no JSON is left behind.
TEST(Apps, inspect_broken_csv) {
  const std::string d = Dir("inspect");
  MakeTestFile("csv_broken_2001", d + "/broken.csv");
  fs::remove(d + "/broken.json");
  const CliRun r =
      RunCli({"inspect", d + "/broken.csv", "--json", d + "/broken.json"});
  EXPECT_EQ(r.exit_status, kExitBadInput);
  EXPECT_FALSE(fs::exists(d + "/broken.json"));
  for (const auto& e : fs::directory_iterator(d)) {
    EXPECT_EQ(e.path().filename().string().find("broken.json"),
              std::string::npos)
        << e.path();
  }
  EXPECT_TRUE(ContainsEre(r.err,
                          "broken\\.csv:2001:[0-9]+: Gyro X \\(deg/s\\): a "
                          "number expected, got 'abc'"))
      << r.err;
}

TEST(Apps, inspect_usage_exit2) {
  EXPECT_EQ(RunCli({"inspect"}).exit_status, kExitUsage);
}

TEST(Apps, inspect_missing_file_exit1) {
  EXPECT_EQ(RunCli({"inspect", Dir("inspect") + "/does-not-exist.csv"})
                .exit_status,
            kExitBadInput);
}

// A campaign file is validated: an unknown key is bad input naming its line.
TEST(Apps, inspect_campaign_unknown_key) {
  const std::string c = Dir("inspect") + "/c.yaml";
  WriteText(c, "name: x\nstations: {A: {}}\nsets: []\nbogus: 1\n");
  const CliRun r = RunCli({"inspect", c});
  EXPECT_EQ(r.exit_status, kExitBadInput);
  EXPECT_TRUE(ContainsEre(r.err,
                          "c\\.yaml:4:1: unknown key 'bogus' in the campaign; "
                          "valid keys: name, site"))
      << r.err;
}

// Hand-edited field files: the reader of the kind they are meant as names
// the line (not "not a file azt knows"); tab-separated KVH CSV is read.
TEST(Apps, inspect_tps_decimal_comma) {
  const std::string f = Dir("field") + "/dc.txt";
  WriteText(f, "TOP 30.00 62.56120 100.0012 1\nTOP 35.20 62,56123 100.0012 1\n");
  const CliRun r = RunCli({"inspect", f});
  EXPECT_EQ(r.exit_status, kExitBadInput);
  EXPECT_TRUE(ContainsEre(
      r.err, "dc.txt:2:11: hz_gon: a number expected.*a decimal comma"))
      << r.err;
}

TEST(Apps, inspect_kvh_tab_separated) {
  const std::string f = Dir("field") + "/tab.csv";
  WriteText(f,
            "Data rate (Hz): 100\nTime (s)\tGyro X (deg/s)\tGyro Y "
            "(deg/s)\tGyro Z (deg/s)\tAccel X (g)\tAccel Y (g)\tAccel Z "
            "(g)\n0.00\t0\t0\t0\t0\t0\t1\n0.01\t0\t0\t0\t0\t0\t1\n0.02\t0\t0");
  const CliRun r = RunCli({"inspect", f});
  ASSERT_EQ(r.exit_status, kExitOk) << r.err;
  EXPECT_TRUE(ContainsEre(r.out + r.err, "samples: *2")) << r.out;
  EXPECT_TRUE(ContainsEre(r.out + r.err, "tab.csv:5")) << r.out << r.err;
}

// --- azt process / montecarlo (issue 4) -----------------------------------
// Each test simulates its own copy of the level turning table, so that the
// tests can run in parallel.

TEST(Apps, process_ok) {
  const std::string d = Dir("process") + "/ok";
  SimulateTurningTable(d, 2);
  const CliRun r =
      RunCli({"process", d + "/campaign.yaml", "--method", "euler1d", "--json",
              d + "/p.json", "--out", d + "/out"});
  ASSERT_EQ(r.exit_status, kExitOk) << r.err;
  const nlohmann::json j = ReadJson(d + "/p.json");
  EXPECT_EQ(j["method"], "euler1d");
  EXPECT_NE(FindKey(j, "orientation_offset_gon"), nullptr);
  EXPECT_NE(FindKey(j, "sigma_mgon"), nullptr);
  EXPECT_TRUE(NonEmptyFile(d + "/out/result.json"));
  EXPECT_TRUE(NonEmptyFile(d + "/out/report.txt"));
  EXPECT_FALSE(fs::exists(d + "/out/covariance.csv"));
  EXPECT_TRUE(NonEmptyFile(d + "/out/heading.dat"));
  EXPECT_TRUE(ContainsEre(r.out,
                          "== summary ==.*TS: 251\\.23456 gon \\(fixed "
                          "datum\\).*TS2: .* mgon.*transfers per "
                          "direction.*== details per set ==.*set set01: .*TS "
                          "-> TS2 .*offset .*set set02: "))
      << r.out;
  EXPECT_EQ((r.out + r.err).find("FAILED"), std::string::npos);
}

// A reading moved into the turn: set01 fails naming the TPS file and line,
// set02 is still processed, exit 1.
TEST(Apps, process_reading_outside) {
  const std::string d = Dir("process") + "/out1";
  SimulateTurningTable(d, 2);
  const std::string tps = d + "/set01_tps.txt";
  WriteText(tps, EditLine(ReadText(tps), 3, [](std::string l) {
              // sed '3s/^\(TS *\)[0-9.]*/\1140.000/'
              if (l.rfind("TS", 0) != 0) return l;
              const std::size_t t = l.find_first_not_of(' ', 2);
              const std::size_t e = l.find_first_not_of("0123456789.", t);
              return l.substr(0, t) + "140.000" + l.substr(e);
            }));
  const CliRun r = RunCli({"process", d + "/campaign.yaml"});
  EXPECT_EQ(r.exit_status, kExitBadInput);
  EXPECT_TRUE(ContainsEre(r.out + r.err,
                          "FAILED sets: set01.*set set01: FAILED\n  "
                          "[^\n]*set01_tps\\.txt:3: reading of station TS at "
                          "t = 140\\.000 s[^\n]*outside every static "
                          "period.*set set02: [0-9]+ samples.*TS -> TS2"))
      << r.out << r.err;
}

TEST(Apps, process_station_missing) {
  const std::string d = Dir("process") + "/miss";
  SimulateTurningTable(d, 2);
  const std::string tps = d + "/set02_tps.txt";
  std::istringstream in(ReadText(tps));
  std::string text, l;
  while (std::getline(in, l)) {
    text += (l.rfind("TS2 ", 0) == 0 ? "TSX " + l.substr(4) : l) + "\n";
  }
  WriteText(tps, text);
  const CliRun r = RunCli({"process", d + "/campaign.yaml"});
  EXPECT_EQ(r.exit_status, kExitBadInput);
  EXPECT_TRUE(ContainsEre(r.out + r.err,
                          "station 'TSX' of [^\n]*set02_tps\\.txt:[0-9]+ is "
                          "not listed under 'stations'"))
      << r.out << r.err;
}

TEST(Apps, process_no_static_period) {
  const std::string d = Dir("process") + "/nost";
  SimulateTurningTable(d, 1);
  const CliRun r =
      RunCli({"process", d + "/campaign.yaml", "--min_static_s", "1000"});
  EXPECT_EQ(r.exit_status, kExitBadInput);
  EXPECT_TRUE(ContainsEre(r.out + r.err,
                          "set01_imu\\.csv: set set01: no static period found"))
      << r.out << r.err;
}

TEST(Apps, process_alignment_too_short) {
  const std::string d = Dir("process") + "/short";
  SimulateTurningTable(d, 1);
  const CliRun r = RunCli({"process", d + "/campaign.yaml", "--method",
                           "euler3d", "--min_alignment_s", "200"});
  EXPECT_EQ(r.exit_status, kExitBadInput);
  EXPECT_TRUE(ContainsEre(r.out + r.err,
                          "set01_imu\\.csv: set set01: the first static "
                          "period .* too short for the alignment \\(expected "
                          "at least 200"))
      << r.out << r.err;
}

// The batch path refuses a set without static periods in the same words
// (on the files of process_no_static_period).
TEST(Apps, process_batch_no_static_period) {
  const std::string d = Dir("process") + "/nost";
  const CliRun r = RunCli({"process", d + "/campaign.yaml", "--method",
                           "batch", "--min_static_s", "1000"});
  EXPECT_EQ(r.exit_status, kExitBadInput);
  EXPECT_TRUE(ContainsEre(r.out + r.err,
                          "set01_imu\\.csv: set set01: no static period found"))
      << r.out << r.err;
}

// --method batch: the joint adjustment with its docs/results.md keys.
TEST(Apps, process_batch) {
  const std::string d = Dir("process") + "/batch";
  SimulateTurningTable(d, 2);
  const CliRun r = RunCli({"process", d + "/campaign.yaml", "--method",
                           "batch", "--json", d + "/p.json"});
  ASSERT_EQ(r.exit_status, kExitOk) << r.err;
  const nlohmann::json j = ReadJson(d + "/p.json");
  EXPECT_EQ(j["method"], "batch");
  for (const char* key : {"variance_factor", "global_test", "outliers",
                          "covariance", "orientation_offset_gon"}) {
    EXPECT_NE(FindKey(j, key), nullptr) << key;
  }
  EXPECT_TRUE(ContainsEre(r.out, "joint adjustment \\(batch\\).*global test"))
      << r.out;
}

TEST(Apps, process_usage_exit2) {
  EXPECT_EQ(RunCli({"process"}).exit_status, kExitUsage);
}

TEST(Apps, process_bad_method_exit2) {
  EXPECT_EQ(RunCli({"process", "x.yaml", "--method", "kalman"}).exit_status,
            kExitUsage);
}

TEST(Apps, montecarlo_small) {
  const std::string json = Dir("process") + "/mc.json";
  fs::remove(json);
  const CliRun r =
      RunCli({"montecarlo", kTurningTable, "--runs", "2", "--sets", "1",
              "--threads", "2", "--seed", "5", "--json", json});
  ASSERT_EQ(r.exit_status, kExitOk) << r.err;
  const nlohmann::json j = ReadJson(json);
  EXPECT_EQ(j["runs"], 2);
  EXPECT_NE(FindKey(j, "error_mgon"), nullptr);
  EXPECT_NE(FindKey(j, "by_transfer"), nullptr);
  EXPECT_NE(FindKey(j, "euler1d"), nullptr);
  EXPECT_EQ(j["methods"]["euler1d"]["sets"]["matched"], 2);
  EXPECT_GT(j["methods"]["euler1d"]["by_transfer"][0]["apriori_sigma_mgon"],
            0.0);
  EXPECT_TRUE(ContainsEre(r.out,
                          "2 runs, seeds 5\\.\\.6.*euler1d +pooled: n 2.*TS "
                          "-> TS2: n 2.*\\(sigma [0-9.]+\\).*sets: 2 "
                          "simulated, 2 processed, 2 with every simulated "
                          "transfer.*euler3d"))
      << r.out;
}

TEST(Apps, montecarlo_batch) {
  const std::string json = Dir("process") + "/mc_batch.json";
  const CliRun r = RunCli({"montecarlo", kTurningTable, "--runs", "2",
                           "--methods", "batch,euler1d", "--json", json});
  ASSERT_EQ(r.exit_status, kExitOk) << r.err;
  EXPECT_NE(FindKey(ReadJson(json), "predicted_sigma_mgon"), nullptr);
}

// --- azt calibrate (issue 5) ----------------------------------------------
// On the simulated calibration campaign, a shaft campaign processed with the
// calibration file, bad calibration files, campaigns that cannot calibrate.

std::string CalDir() { return Dir("calibrate"); }

TEST(Apps, calibrate_setup) {
  const std::string c = CalDir();
  fs::remove_all(c + "/cal");
  fs::remove_all(c + "/shaft");
  const std::string scenarios = std::string(AZT_SOURCE_DIR) + "/examples/scenarios/";
  const CliRun cal =
      RunCli({"simulate", scenarios + "calibration.yaml", "--out", c + "/cal"});
  ASSERT_EQ(cal.exit_status, kExitOk) << cal.err;
  const CliRun shaft =
      RunCli({"simulate", scenarios + "vertical_shaft.yaml", "--out",
              c + "/shaft", "--sets", "2", "--seed", "4"});
  ASSERT_EQ(shaft.exit_status, kExitOk) << shaft.err;
}

TEST(Apps, calibrate) {
  const std::string c = CalDir();
  fs::remove(c + "/cal/calib.yaml");
  fs::remove(c + "/cal/cal.json");
  const CliRun r =
      RunCli({"calibrate", c + "/cal/campaign.yaml", "--out", c + "/cal/",
              "--json", c + "/cal/cal.json", "--imu_id", "KVH-4711"});
  ASSERT_EQ(r.exit_status, kExitOk) << r.err;
  const std::string calib = ReadText(c + "/cal/calib.yaml");
  EXPECT_TRUE(ContainsEre(calib, "(^|\n)format: azt-calibration/1")) << calib;
  EXPECT_NE(calib.find("KVH-4711"), std::string::npos);
  EXPECT_NE(calib.find("azt_version: \"0.1.0\""), std::string::npos);
  const nlohmann::json j = ReadJson(c + "/cal/cal.json");
  for (const char* key : {"imu_to_gap1_offset_sigma_mgon",
                          "gyro_scale_sigma_ppm", "correlation"}) {
    EXPECT_NE(FindKey(j, key), nullptr) << key;
  }
  EXPECT_TRUE(ContainsEre(r.out,
                          "delta +\\(IMU-to-GAP1 offset\\) +100\\.[0-9]+ gon "
                          "+sigma.*epsilon \\(edge tilt\\) +[0-9.-]+ mgon "
                          "+sigma.*gyro scale x +[0-9.-]+ ppm.*gyro scale z "
                          "+[0-9.-]+ ppm.*correlation matrix:.*calibration "
                          "written to"))
      << r.out;
}

// The shaft campaign with `calibration:` instead of the offset (epsilon
// 'estimate': the file's value as prior): batch and euler3d use it.
TEST(Apps, calibrate_process_batch) {
  const std::string s = CalDir() + "/shaft";
  fs::copy_file(CalDir() + "/cal/calib.yaml", s + "/calib.yaml",
                fs::copy_options::overwrite_existing);
  std::string campaign = ReadText(s + "/campaign.yaml");
  campaign = ReplaceLines(campaign, "imu_to_gap1_offset_gon:",
                          "calibration: calib.yaml");
  campaign = ReplaceLines(campaign, "imu_to_gap1_tilt_mgon:",
                          "imu_to_gap1_tilt_mgon: estimate");
  WriteText(s + "/with_calib.yaml", campaign);
  const CliRun r = RunCli({"process", s + "/with_calib.yaml", "--method",
                           "batch", "--json", s + "/p.json"});
  ASSERT_EQ(r.exit_status, kExitOk) << r.err;
  EXPECT_NE(ReadText(s + "/p.json").find("calibration used"), std::string::npos);
  EXPECT_TRUE(ContainsEre(r.out,
                          "calibration used: +delta 100\\.[0-9]+ gon \\+- "
                          "[0-9.]+ mgon, epsilon [0-9.-]+ \\+- [0-9.]+ mgon, "
                          "scale x"))
      << r.out;
}

TEST(Apps, calibrate_process_euler) {
  const std::string s = CalDir() + "/shaft";
  fs::copy_file(CalDir() + "/cal/calib.yaml", s + "/calib.yaml",
                fs::copy_options::overwrite_existing);
  WriteText(s + "/with_calib2.yaml",
            ReplaceLines(ReadText(s + "/campaign.yaml"),
                         "imu_to_gap1_offset_gon:", "calibration: calib.yaml"));
  const CliRun r =
      RunCli({"process", s + "/with_calib2.yaml", "--method", "euler3d"});
  ASSERT_EQ(r.exit_status, kExitOk) << r.err;
  EXPECT_TRUE(ContainsEre(r.out,
                          "calibration epsilon: +not used: the campaign's "
                          "imu_to_gap1_tilt_mgon 0\\.000 mgon takes "
                          "precedence.*calibration used: +delta 100\\."))
      << r.out;
}

// The shaft campaign of calibrate_process_euler with the calibration file
// `name` (written with `content`) instead, processed.
CliRun ProcessWithCalibrationFile(const std::string& name,
                                  const std::string& content) {
  const std::string s = CalDir() + "/shaft";
  WriteText(s + "/" + name + ".yaml", content);
  WriteText(s + "/" + name + "_campaign.yaml",
            ReplaceLines(ReadText(s + "/with_calib2.yaml"), "calibration:",
                         "calibration: " + name + ".yaml"));
  return RunCli({"process", s + "/" + name + "_campaign.yaml"});
}

// Bad calibration files: exit 1 naming file and line.
TEST(Apps, calibrate_bad_file) {
  const CliRun r = ProcessWithCalibrationFile(
      "bad1", ReplaceLines(ReadText(CalDir() + "/cal/calib.yaml"), "format:",
                           "format: azt-calibration/0"));
  EXPECT_EQ(r.exit_status, kExitBadInput);
  EXPECT_TRUE(ContainsEre(
      r.out + r.err, "bad1\\.yaml:[0-9]+:[0-9]+: format: 'azt-calibration/1' "
                     "expected"))
      << r.out << r.err;
}

TEST(Apps, calibrate_bad_key) {
  const CliRun r = ProcessWithCalibrationFile(
      "bad2", ReadText(CalDir() + "/cal/calib.yaml") + "delta_gon: 100\n");
  EXPECT_EQ(r.exit_status, kExitBadInput);
  EXPECT_TRUE(ContainsEre(r.out + r.err,
                          "bad2\\.yaml:[0-9]+:1: unknown key 'delta_gon' in "
                          "the calibration file"))
      << r.out << r.err;
}

// No known station: a clear refusal, no file written.
TEST(Apps, calibrate_no_known_station) {
  const std::string c = CalDir() + "/cal";
  WriteText(c + "/unknown.yaml",
            ReplaceLines(ReadText(c + "/campaign.yaml"), "  TS: ", "  TS: {}"));
  fs::remove(c + "/none.yaml");
  const CliRun r =
      RunCli({"calibrate", c + "/unknown.yaml", "--out", c + "/none.yaml"});
  EXPECT_EQ(r.exit_status, kExitBadInput);
  EXPECT_FALSE(fs::exists(c + "/none.yaml"));
  EXPECT_TRUE(ContainsEre(r.out + r.err,
                          "needs at least one station with a known "
                          "orientation"))
      << r.out << r.err;
}

// A shaft campaign cannot calibrate epsilon or the scale factors: the notes
// say which pose or rotation is missing.
TEST(Apps, calibrate_unobservable) {
  const std::string s = CalDir() + "/shaft";
  const CliRun r = RunCli({"calibrate", s + "/campaign.yaml", "--out",
                           s + "/shaft_calib.yaml"});
  ASSERT_EQ(r.exit_status, kExitOk) << r.err;
  const std::string calib = ReadText(s + "/shaft_calib.yaml");
  EXPECT_NE(calib.find("gyro_scale_ppm: [null, null, null]"), std::string::npos)
      << calib;
  EXPECT_TRUE(ContainsEre(calib, "(^|\n)imu_to_gap1_tilt_mgon: null")) << calib;
  EXPECT_TRUE(ContainsEre(r.out,
                          "note: gyro scale x not determined, fixed at 0 ppm: "
                          "the largest rotation about the IMU x axis.*note: "
                          "epsilon not [^\n]*tilted by at most"))
      << r.out;
}

TEST(Apps, calibrate_usage_exit2) {
  EXPECT_EQ(RunCli({"calibrate", "x.yaml"}).exit_status, kExitUsage);
}

// A calibration file with only scale z (delta null): without
// imu_to_gap1_offset_gon in the campaign that is an error naming the
// campaign's calibration line; with the offset given, the scale prior is
// used and the campaign's delta kept.
TEST(Apps, calibrate_null_delta) {
  const std::string s = CalDir() + "/shaft";
  WriteText(s + "/onlyz.yaml",
            "format: azt-calibration/1\nimu_to_gap1_offset_gon: "
            "null\nimu_to_gap1_tilt_mgon: null\ngyro_scale_ppm: [null, null, "
            "20]\ngyro_scale_sigma_ppm: [null, null, 2]\ncovariance:\n  "
            "parameters: [gyro_scale_z]\n  units: [ppm]\n  matrix:\n    - "
            "[4]\n");
  const std::string campaign = ReadText(s + "/campaign.yaml");
  WriteText(s + "/onlyz_campaign.yaml",
            ReplaceLines(campaign, "imu_to_gap1_offset_gon:",
                         "calibration: onlyz.yaml"));
  const CliRun no_delta =
      RunCli({"process", s + "/onlyz_campaign.yaml", "--method", "batch"});
  EXPECT_EQ(no_delta.exit_status, kExitBadInput);
  EXPECT_TRUE(ContainsEre(no_delta.out + no_delta.err,
                          "onlyz_campaign\\.yaml:[0-9]+: "
                          "imu_to_gap1_offset_gon is not given and the "
                          "calibration file [^\n]*onlyz\\.yaml has no delta"))
      << no_delta.out << no_delta.err;
  WriteText(s + "/onlyz2_campaign.yaml",
            ReplaceLines(campaign, "imu_to_gap1_tilt_mgon:",
                         "calibration: onlyz.yaml"));
  const CliRun with_delta =
      RunCli({"process", s + "/onlyz2_campaign.yaml", "--method", "batch"});
  ASSERT_EQ(with_delta.exit_status, kExitOk) << with_delta.err;
  EXPECT_TRUE(ContainsEre(with_delta.out,
                          "calibration used: +scale z 20\\.00 \\+- 2\\.00 ppm"))
      << with_delta.out;
}

}  // namespace
}  // namespace cli
}  // namespace azt
