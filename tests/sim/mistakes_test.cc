// The field mistakes of issue "plausible inputs" through the whole chain:
// the scenario's `mistakes:` block writes each of them into the simulated
// files (sim/mistakes.h), ProcessCampaignFile reads them with euler1d,
// euler3d and batch, and none may give a wrong orientation as if all were
// well: each ends in an error naming the cause, in a model rejection
// (exit 3), or in the right answer within 3 sigma. Clean simulated
// campaigns of every bundled scenario stay quiet.
#include "sim/mistakes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "estimator/campaign_processing.h"
#include "estimator/plausibility.h"
#include "io/errors.h"
#include "models/angle.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "tests/sim_campaign.h"
#include "tests/test_util.h"

namespace azt {
namespace {

std::string ExampleText(const std::string& name) {
  std::ifstream in(std::string(AZT_SOURCE_DIR) + "/examples/scenarios/" +
                   name);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

enum class Outcome { kError, kRejected, kRight, kWrong };

struct RunResult {
  Outcome outcome = Outcome::kWrong;
  std::string text;  // the error, or the findings, or the deviation
};

const char* MethodLabel(Method m) { return MethodName(m); }

// Simulates the shaft (2 sets) into `dir` and writes the mistakes into its
// files; returns the scenario.
Scenario SimulateWithMistakes(const std::string& mistakes_yaml,
                              const std::string& dir, std::uint64_t seed) {
  const Scenario s = ParseScenario(
      ExampleText("vertical_shaft.yaml") + mistakes_yaml, "shaft.yaml");
  SimulationOptions so;
  so.out_dir = dir;
  so.sets = 2;
  so.seed = seed;
  const SimulationResult sim = Simulate(s, so);
  ApplyMistakes(s, dir, sim);
  return s;
}

// Processes the campaign in `dir` (simulated from `s`) with `method`.
RunResult Process(const Scenario& s, const std::string& dir, Method method) {
  CampaignProcessOptions po;
  po.method = method;
  RunResult run;
  ProcessResult r;
  try {
    r = ProcessCampaignFile(dir + "/campaign.yaml", po);
  } catch (const InputError& e) {
    run.outcome = Outcome::kError;
    run.text = e.what();
    return run;
  }
  if (!r.AllSetsOk()) {
    run.outcome = Outcome::kError;
    for (const SetResult& sr : r.sets)
      if (!sr.ok) run.text += sr.error + "\n";
    return run;
  }
  if (r.ModelRejected()) {
    run.outcome = Outcome::kRejected;
    for (const Finding& f : r.AllFindings())
      if (f.severity == FindingSeverity::kModelRejected)
        run.text += f.check + ": " + f.message + "\n";
    return run;
  }
  const double truth_rad = s.stations[s.StationIndex("BOTTOM")].orientation_rad;
  for (const StationResult& st : r.stations) {
    if (st.name != "BOTTOM") continue;
    const double d = WrapRadSymmetric(st.orientation_rad - truth_rad);
    run.text = "BOTTOM " + std::to_string(RadToMgon(d)) + " mgon off, sigma " +
               std::to_string(RadToMgon(st.sigma_rad)) + " mgon";
    run.outcome = std::fabs(d) <= 3.0 * st.sigma_rad ? Outcome::kRight
                                                     : Outcome::kWrong;
  }
  return run;
}

struct Row {
  const char* name;
  const char* mistakes;
  Outcome expected;
  const char* cause;  // in the error or finding
};

const Row kRows[] = {
    {"gyro_rad_s", "mistakes: {gyro_units: rad_s_as_deg_s}\n", Outcome::kError,
     "rad/s under a (deg/s) header"},
    {"tps_degrees", "mistakes: {tps_degrees: true}\n", Outcome::kError,
     "in degrees"},
    {"face_two", "mistakes: {face_two_unreduced: true}\n", Outcome::kError,
     "face-II reading not reduced"},
    {"mislabel",
     "mistakes: {mislabel: [{set: 1, station: BOTTOM, reading: 2, as: TOP}]}\n",
     Outcome::kError, "labelled with the wrong station (here TOP)"},
    {"accel_m_s2", "mistakes: {accel_units: m_s2_as_g}\n", Outcome::kError,
     "m/s^2 under a (g) header"},
    {"gyro_flip_z", "mistakes: {gyro_axis_flip: z}\n", Outcome::kRejected,
     "sign is reversed"},
};

class MistakeRow : public testing::TestWithParam<Row> {};

// One simulation per row, processed with each method (processing reads the
// files only).
TEST_P(MistakeRow, ErrorOrRejectedNamingTheCauseWithEveryMethod) {
  const Row& row = GetParam();
  const std::string dir = test::TempDir() + "/" + row.name;
  const Scenario s = SimulateWithMistakes(row.mistakes, dir, 11);
  for (Method m : {Method::kEuler1d, Method::kEuler3d, Method::kBatch}) {
    const RunResult run = Process(s, dir, m);
    EXPECT_NE(run.outcome, Outcome::kWrong)
        << row.name << " " << MethodLabel(m) << ": " << run.text;
    EXPECT_EQ(run.outcome, row.expected)
        << row.name << " " << MethodLabel(m) << ": " << run.text;
    EXPECT_NE(run.text.find(row.cause), std::string::npos)
        << row.name << " " << MethodLabel(m) << ": " << run.text;
  }
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Plausibility, MistakeRow, testing::ValuesIn(kRows),
                         [](const testing::TestParamInfo<Row>& i) {
                           return std::string(i.param.name);
                         });

// Without mistakes the same campaign is right within 3 sigma, quiet.
TEST(CleanShaft, RightWithEveryMethod) {
  const std::string dir = test::TempDir() + "/clean";
  const Scenario s = SimulateWithMistakes("", dir, 11);
  for (Method m : {Method::kEuler1d, Method::kEuler3d, Method::kBatch}) {
    const RunResult run = Process(s, dir, m);
    EXPECT_EQ(run.outcome, Outcome::kRight) << MethodLabel(m) << ": " << run.text;
  }
  std::filesystem::remove_all(dir);
}

TEST(Mistakes, ScenarioKeysAreValidated) {
  const std::string base = ExampleText("vertical_shaft.yaml");
  EXPECT_THROW(ParseScenario(base + "mistakes: {gyro_units: furlongs}\n", "x"),
               InputError);
  EXPECT_THROW(ParseScenario(base + "mistakes: {typo: true}\n", "x"), InputError);
  EXPECT_THROW(
      ParseScenario(base + "mistakes: {mislabel: [{set: 1, station: BOTTOM, "
                           "reading: 9, as: TOP}]}\n",
                    "x"),
      InputError);
  const Scenario s = ParseScenario(
      base + "mistakes: {gyro_axis_flip: y, face_two_unreduced: true}\n", "x");
  EXPECT_EQ(s.mistakes.gyro_axis_flip, 1);
  EXPECT_TRUE(s.mistakes.face_two_unreduced);
  EXPECT_FALSE(s.mistakes.tps_degrees);
}

// Clean sets of every bundled scenario, the static periods as simulated
// (tests/sim_campaign.h, so that the checks are tested apart from the motion
// detection): no check throws and none speaks. The Monte Carlo behind the
// false-alarm rate of docs/plausibility.md is the same over many seeds,
// through the files and `azt process`.
// AZT_PLAUSIBILITY_SEEDS=N runs N seeds per scenario (the Monte Carlo of
// docs/plausibility.md); CI runs one.
TEST(CleanScenarios, PlausibilityChecksStayQuiet) {
  const std::string folder = std::string(AZT_SOURCE_DIR) + "/examples/scenarios";
  const char* env = std::getenv("AZT_PLAUSIBILITY_SEEDS");
  const int seeds = env ? std::max(1, std::atoi(env)) : 1;
  int runs = 0, sets_checked = 0, findings = 0;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (int k = 0; k < seeds; ++k)
  for (const std::filesystem::path& path : files) {
    const auto entry = std::filesystem::directory_entry(path);
    const Scenario s = LoadScenario(entry.path().string());
    // A settling platform still turns in the first seconds of its
    // simulated rests (that is the scenario's point, docs/rests.md): the
    // detected rests exclude the settle, the simulated ones do not.
    if (s.settle.enabled) continue;
    SimulationOptions so;
    so.write_files = false;
    so.keep_samples = true;
    so.sets = std::min(s.sets.count, 2);
    so.seed = 1000 + runs;
    SimulationResult sim = Simulate(s, so);
    const CampaignData c = test::SimulationToCampaign(s, &sim);
    const PlausibilityContext ctx{c.site, c.imu, c.ac_sigma_rad};
    for (const SetData& set : c.sets) {
      std::vector<Finding> f;
      try {
        f = CheckSetPlausibility(ctx, set);
      } catch (const InputError& e) {
        ADD_FAILURE() << entry.path().filename() << ": " << e.what();
        ++findings;
      }
      for (const Finding& x : f)
        ADD_FAILURE() << entry.path().filename() << ": " << x.check << ": "
                      << x.message;
      findings += static_cast<int>(f.size());
      ++sets_checked;
    }
    EXPECT_NO_THROW(CheckDatum(c, "campaign.yaml", 1));
    ++runs;
  }
  EXPECT_GE(runs, 10);
  std::cout << runs << " clean campaigns, " << sets_checked
            << " sets checked, " << findings << " plausibility findings\n";
}

}  // namespace
}  // namespace azt
