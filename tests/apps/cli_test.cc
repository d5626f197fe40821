// The azt_cli library in-process: command dispatch, option parsing and its
// usage errors (exit 2), each command's argument checks, and the printed
// output of a few commands captured from the streams.
#include <gtest/gtest.h>

#include <cstdio>
#include <unistd.h>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/azt/command.h"
#include "apps/azt/commands.h"
#include "tests/apps/cli_run.h"

namespace azt {
namespace cli {
namespace {

using testing::ContainsEre;
using testing::ReadText;
using testing::RunCli;
using testing::WriteText;

std::string Scratch(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("azt_cli_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string Scenario(const std::string& name) {
  return std::string(AZT_SOURCE_DIR) + "/examples/scenarios/" + name;
}

// --- dispatch -------------------------------------------------------------

TEST(CliDispatch, NoCommandIsAUsageError) {
  const auto r = RunCli({});
  EXPECT_EQ(r.exit_status, kExitUsage);
  EXPECT_NE(r.err.find("azt: no command given"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("see 'azt --help'"), std::string::npos);
  EXPECT_TRUE(r.out.empty());
}

TEST(CliDispatch, UnknownCommandIsAUsageError) {
  const auto r = RunCli({"frobnicate"});
  EXPECT_EQ(r.exit_status, kExitUsage);
  EXPECT_NE(r.err.find("unknown command 'frobnicate'"), std::string::npos);
  const auto h = RunCli({"help", "frobnicate"});
  EXPECT_EQ(h.exit_status, kExitUsage);
  EXPECT_NE(h.err.find("unknown command 'frobnicate'"), std::string::npos);
}

TEST(CliDispatch, OverviewListsEveryCommand) {
  for (const char* flag : {"--help", "-h", "help"}) {
    const auto r = RunCli({flag});
    EXPECT_EQ(r.exit_status, kExitOk) << flag;
    EXPECT_NE(r.out.find("commands:"), std::string::npos) << flag;
    for (const Command& c : AllCommands()) {
      EXPECT_NE(r.out.find(std::string("  ") + c.name + " "),
                std::string::npos)
          << c.name;
      EXPECT_NE(r.out.find(c.summary), std::string::npos) << c.name;
    }
    EXPECT_NE(r.out.find("3 results written, model rejected"),
              std::string::npos);
    EXPECT_TRUE(r.err.empty());
  }
}

TEST(CliDispatch, CommandHelpShowsSynopsisAndOptions) {
  const auto r = RunCli({"help", "process"});
  EXPECT_EQ(r.exit_status, kExitOk);
  EXPECT_EQ(r.out.rfind("usage: azt process CAMPAIGN.yaml", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("  --method (string, default '')"), std::string::npos);
  // Doubles as the shortest text that reads back.
  EXPECT_NE(r.out.find("velocity_threshold_m_s (double, default '0.05')"),
            std::string::npos);
  EXPECT_EQ(r.out.find("00000000"), std::string::npos);
  // --help after the verb is the same text, whatever else is given.
  const auto again = RunCli({"process", "x.yaml", "--bogus", "--help"});
  EXPECT_EQ(again.exit_status, kExitOk);
  EXPECT_EQ(again.out, r.out);
  EXPECT_EQ(RunCli({"version", "-h"}).out.rfind("usage: azt version", 0), 0u);
}

TEST(CliDispatch, VersionPrintsTheVersion) {
  EXPECT_EQ(RunCli({"--version"}).out, "azt 0.1.0\n");
  const auto r = RunCli({"version"});
  EXPECT_EQ(r.exit_status, kExitOk);
  EXPECT_EQ(r.out, "azt 0.1.0\n");
  const auto bad = RunCli({"version", "extra"});
  EXPECT_EQ(bad.exit_status, kExitUsage);
  EXPECT_NE(bad.err.find("'version' takes no arguments"), std::string::npos);
  EXPECT_NE(bad.err.find("usage: azt version"), std::string::npos);
}

TEST(CliDispatch, EveryCommandHasHelpAndKnownFlags) {
  for (const Command& c : AllCommands()) {
    EXPECT_EQ(std::string(c.synopsis).rfind(c.name, 0), 0u) << c.name;
    EXPECT_FALSE(std::string(c.help).empty()) << c.name;
    for (const std::string& f : c.flags) {
      gflags::CommandLineFlagInfo info;
      EXPECT_TRUE(gflags::GetCommandLineFlagInfo(f.c_str(), &info))
          << c.name << " --" << f;
    }
  }
}

// --- option parsing -------------------------------------------------------

TEST(CliOptions, UnknownOptionIsAUsageError) {
  const auto r = RunCli({"version", "--bogus"});
  EXPECT_EQ(r.exit_status, kExitUsage);
  EXPECT_NE(r.err.find("unknown option '--bogus' for 'azt version'"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("usage: azt version"), std::string::npos);
}

TEST(CliOptions, OptionOfAnotherVerbIsRefused) {
  // --runs belongs to montecarlo, not to inspect.
  const auto r = RunCli({"inspect", "x.csv", "--runs", "3"});
  EXPECT_EQ(r.exit_status, kExitUsage);
  EXPECT_NE(r.err.find("unknown option '--runs' for 'azt inspect'"),
            std::string::npos);
}

TEST(CliOptions, MissingAndMalformedValues) {
  const auto missing = RunCli({"montecarlo", "x.yaml", "--runs"});
  EXPECT_EQ(missing.exit_status, kExitUsage);
  EXPECT_NE(missing.err.find("option --runs needs a value"), std::string::npos);
  const auto bad = RunCli({"montecarlo", "x.yaml", "--runs", "abc"});
  EXPECT_EQ(bad.exit_status, kExitUsage);
  EXPECT_NE(bad.err.find("invalid value 'abc' for option --runs (int32 "
                         "expected)"),
            std::string::npos)
      << bad.err;
  const auto eq = RunCli({"process", "x.yaml", "--min_static_s=abc"});
  EXPECT_EQ(eq.exit_status, kExitUsage);
  EXPECT_NE(eq.err.find("invalid value 'abc' for option --min_static_s"),
            std::string::npos);
}

TEST(CliOptions, ValuesReachTheCommand) {
  // --sets=100 (with '=') and --sets 100 reach the range check alike; a
  // single dash works too.
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"plan", "x.yaml", "--sets=100"},
        std::vector<std::string>{"plan", "x.yaml", "--sets", "100"},
        std::vector<std::string>{"plan", "x.yaml", "-sets", "100"}}) {
    const auto r = RunCli(args);
    EXPECT_EQ(r.exit_status, kExitUsage) << args[2];
    EXPECT_NE(r.err.find("--sets must be from 1 to 99"), std::string::npos);
  }
}

TEST(CliOptions, OptionsAreResetBetweenRuns) {
  // The helper restores the defaults: a second run does not see --sets.
  EXPECT_EQ(RunCli({"plan", "x.yaml", "--sets", "100"}).exit_status,
            kExitUsage);
  const auto r = RunCli({"plan", Scratch("absent.yaml")});
  EXPECT_EQ(r.exit_status, kExitBadInput) << r.err;
}

TEST(CliOptions, DoubleDashEndsTheOptions) {
  // After "--" an argument that looks like an option is positional.
  const auto r = RunCli({"inspect", "--", "--bogus"});
  EXPECT_EQ(r.exit_status, kExitBadInput) << r.err;
  EXPECT_NE(r.err.find("azt inspect: error: "), std::string::npos);
  EXPECT_NE(r.err.find("--bogus"), std::string::npos);
}

TEST(CliOptions, BoolOptionsAndTheirNegation) {
  // --export_datum_sigma is a bool: no value taken, --no... accepted; the
  // run then fails on the missing campaign (bad input), not on the option.
  for (const char* flag : {"--export_datum_sigma", "--noexport_datum_sigma",
                           "--export_datum_sigma=false", "-v", "--verbose"}) {
    const auto r = RunCli({"process", Scratch("absent.yaml"), flag});
    EXPECT_EQ(r.exit_status, kExitBadInput) << flag << ": " << r.err;
  }
  EXPECT_EQ(RunCli({"process", "x.yaml", "--export_datum_sigma=maybe"})
                .exit_status,
            kExitUsage);
}

// --- argument checks of each command (usage errors, exit 2) ---------------

struct UsageCase {
  std::vector<std::string> args;
  const char* message;
};

TEST(CliArguments, EachCommandChecksItsArguments) {
  const std::vector<UsageCase> cases = {
      {{"inspect"}, "'inspect' takes exactly one FILE"},
      {{"inspect", "a", "b"}, "'inspect' takes exactly one FILE"},
      {{"process"}, "'process' takes one campaign file"},
      {{"process", "x.yaml", "--method", "kalman"},
       "--method must be euler1d, euler3d or batch, not 'kalman'"},
      {{"process", "x.yaml", "--units", "rad"},
       "--units must be gon or deg, not 'rad'"},
      {{"process", "x.yaml", "--export", "csv"},
       "--export writes into the --out folder; give --out DIR"},
      {{"process", "x.yaml", "--min_static_s", "-1"},
       "--min_static_s must be >= 0"},
      {{"process", "x.yaml", "--lowpass_hz", "nan"}, "--lowpass_hz must be >= 0"},
      {{"simulate"}, "'simulate' takes exactly one SCENARIO.yaml"},
      {{"simulate", "x.yaml"}, "--out DIR is required"},
      {{"simulate", "x.yaml", "--out", "d", "--seed", "-2"},
       "--seed must be >= 0"},
      {{"simulate", "x.yaml", "--out", "d", "--sets", "100"},
       "--sets must be from 1 to 99"},
      {{"simulate", "x.yaml", "--out", "d", "--gross_error_mgon", "1e7"},
       "--gross_error_mgon must be finite, |x| < 1e6"},
      {{"montecarlo"}, "'montecarlo' takes one SCENARIO.yaml"},
      {{"montecarlo", "x.yaml", "--runs", "0"}, "--runs must be >= 1"},
      {{"montecarlo", "x.yaml", "--threads", "-1"}, "--threads must be >= 0"},
      {{"montecarlo", "x.yaml", "--seed", "-3"}, "--seed must be >= 0"},
      {{"montecarlo", "x.yaml", "--sets", "-1"}, "--sets must be from 1 to 99"},
      {{"montecarlo", "x.yaml", "--methods", "kalman"},
       "--methods: unknown method 'kalman' (euler1d, euler3d, batch)"},
      {{"montecarlo", "x.yaml", "--methods", ","}, "--methods names no method"},
      {{"montecarlo", "x.yaml", "--gross_error_mgon", "inf"},
       "--gross_error_mgon must be finite"},
      {{"plan"}, "'plan' takes one SCENARIO.yaml"},
      {{"plan", "x.yaml", "--sets", "100"}, "--sets must be from 1 to 99"},
      {{"calibrate"}, "'calibrate' takes one campaign file"},
      {{"calibrate", "x.yaml"}, "'calibrate' needs --out calib.yaml"},
      {{"allan"}, "'allan' takes one IMU log"},
      {{"version", "x"}, "'version' takes no arguments"},
  };
  for (const UsageCase& c : cases) {
    std::string line;
    for (const std::string& a : c.args) line += a + " ";
    const auto r = RunCli(c.args);
    EXPECT_EQ(r.exit_status, kExitUsage) << line << "\n" << r.err;
    EXPECT_NE(r.err.find(std::string("azt: ") + c.message), std::string::npos)
        << line << "\n" << r.err;
    EXPECT_NE(r.err.find("usage: azt " + c.args[0]), std::string::npos)
        << line;
    EXPECT_TRUE(r.out.empty()) << line;
  }
}

TEST(CliArguments, ValidArgumentsPassTheChecks) {
  // The same commands with the argument fixed get past the usage checks
  // and fail on the file that is not there (bad input, exit 1).
  const std::string absent = Scratch("absent.yaml");
  const std::vector<std::vector<std::string>> cases = {
      {"inspect", absent},
      {"process", absent, "--method", "euler1d", "--units", "deg"},
      {"simulate", absent, "--out", Scratch("sim"), "--sets", "99", "--seed",
       "0", "--gross_error_mgon", "5"},
      {"montecarlo", absent, "--runs", "1", "--methods", "batch,euler1d"},
      {"plan", absent, "--sets", "1"},
      {"calibrate", absent, "--out", Scratch("c.yaml")},
      {"allan", Scratch("absent.csv")},
  };
  for (const auto& args : cases) {
    const auto r = RunCli(args);
    EXPECT_EQ(r.exit_status, kExitBadInput) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find("azt " + args[0] + ": error: "), std::string::npos)
        << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(Scratch("sim")));
  EXPECT_FALSE(std::filesystem::exists(Scratch("c.yaml")));
}

// --- printed output -------------------------------------------------------

TEST(CliOutput, InspectTpsFileAndItsJson) {
  const std::string tps = Scratch("tps.txt");
  const std::string json = Scratch("tps.json");
  WriteText(tps,
            "TOP 35.20 62.56123 100.0012 1\n"
            "TOP 41.75 262.56131 299.9990 2\n"
            "BOTTOM 120.00 12.00000\n");
  const auto r = RunCli({"inspect", tps, "--json", json});
  ASSERT_EQ(r.exit_status, kExitOk) << r.err;
  EXPECT_EQ(r.out.rfind("file:             " + tps + "\n", 0), 0u) << r.out;
  EXPECT_TRUE(ContainsEre(r.out, "readings: +3\n")) << r.out;
  EXPECT_TRUE(ContainsEre(r.out, "TOP: 2 readings \\(face I 1, face II 1\\)"))
      << r.out;
  EXPECT_TRUE(ContainsEre(r.out, "BOTTOM: 1 readings? \\(face I 1"))
      << r.out;
  const nlohmann::json j = nlohmann::json::parse(ReadText(json));
  EXPECT_EQ(j["file"], tps);
  EXPECT_EQ(j["readings"], 3);
  EXPECT_EQ(j["stations"], nlohmann::json({"TOP", "BOTTOM"}));
}

TEST(CliOutput, BadInputNamesTheLineAndWritesNothing) {
  const std::string tps = Scratch("dc.txt");
  const std::string json = Scratch("dc.json");
  std::remove(json.c_str());
  WriteText(tps, "TOP 30.00 62.56120 100.0012 1\nTOP 35.20 62,56123 1 1\n");
  const auto r = RunCli({"inspect", tps, "--json", json});
  EXPECT_EQ(r.exit_status, kExitBadInput);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(ContainsEre(r.err, "^azt inspect: error: .*dc\\.txt:2:11: "
                                 "hz_gon: a number expected"))
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(json));
}

TEST(CliOutput, PlanPrintsTheTransfersAndStations) {
  const std::string json = Scratch("plan.json");
  const auto r =
      RunCli({"plan", Scenario("turning_table_level.yaml"), "--json", json});
  ASSERT_EQ(r.exit_status, kExitOk) << r.err;
  EXPECT_TRUE(ContainsEre(r.out,
                          "^predicted precision of '[^']+' \\(batch "
                          "adjustment at the noise-free truth"))
      << r.out;
  EXPECT_TRUE(ContainsEre(r.out, "transfers \\(each ride on its own\\):\n  "
                                 "set01 +TS -> TS2: sigma [0-9.]+ mgon\n"))
      << r.out;
  EXPECT_TRUE(ContainsEre(r.out, "stations \\(joint adjustment of all sets\\):"
                                 "\n  TS +fixed datum\n  TS2 +sigma [0-9.]+ "
                                 "mgon\n"))
      << r.out;
  const nlohmann::json j = nlohmann::json::parse(ReadText(json));
  EXPECT_EQ(j["method"], "batch");
  ASSERT_FALSE(j["transfers"].empty());
  EXPECT_GT(j["transfers"][0]["sigma_mgon"].get<double>(), 0.0);
  EXPECT_EQ(j["stations"]["TS"]["known"], true);
}

}  // namespace
}  // namespace cli
}  // namespace azt
