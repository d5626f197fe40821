// azt process CAMPAIGN.yaml [--method euler1d|euler3d|batch] [--json F]
//             [--out DIR] [--units gon|deg] [--export csv,json,gama,jag3d]
// A thin layer over estimator/campaign_processing.h: the readable report
// on stdout, the docs/results.md JSON with --json; in --out the report (report.txt),
// the JSON (result.json), the covariance export for network adjustment
// (estimator/report/network_export.h) and the plots. All content is computed
// before the first file is written, each file is written atomically;
// nothing is written on exit status 1 or 2, and everything (marked as
// rejected in its status) on exit status 3, when a model test rejected the
// results.
#include <gflags/gflags.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>
#include <iterator>
#include <iostream>
#include <sstream>
#include <string>

#include "apps/azt/command.h"
#include "apps/azt/common_flags.h"
#include "apps/azt/plots.h"
#include "apps/azt/process_flags.h"
#include "estimator/batch/problem.h"
#include "estimator/campaign_processing.h"
#include "estimator/report/network_export.h"
#include "estimator/report/process_report.h"
#include "estimator/report/report_html.h"
#include "io/atomic_file.h"
#include "io/campaign.h"
#include "io/errors.h"
#include "io/gnuplot.h"
#include "io/sha256.h"
#include "models/angle.h"

DEFINE_string(method, "",
              "euler1d | euler3d | batch; default: the campaign's "
              "processing.method, else batch");
DEFINE_string(units, "gon",
              "gon | deg: angles of the report and plots in gon and mgon "
              "(default) or degrees and arc seconds; the JSON keeps gon/mgon");
DEFINE_string(export, "all",
              "with --out and --method batch: network-adjustment files to "
              "write, a list of csv, json, gama, jag3d, or all (default: "
              "those the campaign allows; gama and jag3d need a station "
              "'reference'), or none");
DEFINE_bool(export_datum_sigma, false,
            "with --out and --method batch: the exported station "
            "covariance includes the sigma of the weighted known stations "
            "(for a network that does not hold the datum); default: "
            "conditional on the datum (docs/exports.md)");
// Shared with 'simulate' (defined in cmd_simulate.cc): here the folder for
// report.txt, result.json, the exports and the plots.
DECLARE_string(out);

namespace azt {
namespace cli {
namespace {

struct ExportChoice {
  bool csv = false, json = false, gama = false, jag3d = false;
  bool named = false;  // formats named explicitly: each must be written
};

ExportChoice ParseExport(const std::string& list) {
  ExportChoice c;
  std::stringstream in(list);
  std::string item;
  int count = 0;
  while (std::getline(in, item, ',')) {
    ++count;
    if (item == "all") {
      c.csv = c.json = c.gama = c.jag3d = true;
    } else if (item == "none") {
    } else if (item == "csv") {
      c.csv = c.named = true;
    } else if (item == "json") {
      c.json = c.named = true;
    } else if (item == "gama") {
      c.gama = c.named = true;
    } else if (item == "jag3d") {
      c.jag3d = c.named = true;
    } else {
      throw UsageError{
          "--export takes a list of csv, json, gama, jag3d, "
          "all, none; not '" +
          item + "'"};
    }
  }
  if (count == 0) throw UsageError{"--export: an empty list"};
  return c;
}

struct OutFile {
  std::string name;  // in the output folder
  std::string content;
};

// The network-adjustment exports of a batch result, in memory. Formats the
// campaign cannot give (no station reference) are skipped with a note
// unless they were named explicitly, which is an InputError.
std::vector<OutFile> BuildExports(const std::string& campaign_path,
                                  const ProcessResult& r,
                                  const ExportChoice& choice,
                                  std::string* section) {
  std::vector<OutFile> files;
  std::ostringstream s;
  s << "\nnetwork adjustment export (in the --out folder):\n";
  if (!r.batch) {
    if (choice.named) {
      throw UsageError{"--export: the covariance export needs --method batch"};
    }
    s << "  none: the covariance export needs --method batch\n";
    *section = s.str();
    return files;
  }
  const Campaign campaign = LoadCampaign(campaign_path);
  ExportOptions options;
  options.include_datum_sigma = FLAGS_export_datum_sigma;
  options.stations = &campaign.stations;
  options.frame = r.frame;
  const NetworkExport ex = BuildNetworkExport(*r.batch, campaign.name, options);
  for (const std::string& h : ex.header) s << "  " << h << "\n";
  if (choice.csv) files.push_back({"covariance.csv", CovarianceCsv(ex)});
  if (choice.json) {
    files.push_back({"covariance.json", CovarianceJson(ex).dump(2) + "\n"});
  }
  std::size_t stations = 0;
  for (const ExportParameter& p : ex.parameters)
    stations += p.kind == ExportParameter::Kind::kStation;
  if (choice.csv || choice.json) {
    s << "  covariance.csv/.json: " << stations << " station orientation(s), "
      << ex.parameters.size() - stations
      << " transfer(s), full covariance (mgon^2)\n";
  }
  if (choice.gama || choice.jag3d) {
    const AzimuthExport az = BuildAzimuthExport(ex, campaign.stations);
    for (const std::string& note : az.notes) s << "  note: " << note << "\n";
    if (az.azimuths.empty()) {
      if (choice.named) {
        throw InputError(campaign.path, 0,
                         "--export gama/jag3d: no estimated station has a "
                         "'reference' (stations: NAME: {reference: {target: "
                         "POINT, hz_gon: READING}})");
      }
      s << "  gama-local.xml, jag3d-directions.txt: not written (no "
           "estimated station has a 'reference')\n";
    } else {
      std::ostringstream d;
      d << "azt " << MethodName(r.method) << " adjustment of campaign '"
        << campaign.name << "', a-posteriori variance factor "
        << r.batch->variance_factor << ".";
      if (choice.gama) {
        files.push_back({"gama-local.xml", GamaLocalXml(az, d.str())});
      }
      int jag3d_line = 0;
      const std::string jag3d_refusal =
          choice.jag3d ? Jag3dRefusal(az, &jag3d_line) : std::string();
      if (!jag3d_refusal.empty()) {
        if (choice.named) {
          throw InputError(campaign.path, jag3d_line,
                           "--export jag3d: " + jag3d_refusal);
        }
        s << "  jag3d-directions.txt: not written: " << jag3d_refusal << "\n";
      } else if (choice.jag3d) {
        files.push_back(
            {"jag3d-directions.txt", Jag3dDirections(az, campaign.name)});
      }
      const bool jag3d = choice.jag3d && jag3d_refusal.empty();
      s << "  " << (choice.gama ? "gama-local.xml " : "")
        << (jag3d ? "jag3d-directions.txt " : "") << "with "
        << az.azimuths.size() << " azimuth(s):";
      for (const AzimuthObservation& a : az.azimuths)
        s << " " << a.from << "->" << a.to;
      s << "\n";
    }
  }
  *section = s.str();
  return files;
}

#ifndef AZT_VERSION_STRING
#define AZT_VERSION_STRING "unknown"
#endif

// The campaign file, its calibration file and every set's IMU log and TPS
// files, each once, in campaign order.
std::vector<std::string> CampaignInputPaths(const Campaign& c) {
  std::vector<std::string> paths{c.path};
  auto add = [&](const std::string& p) {
    if (std::find(paths.begin(), paths.end(), p) == paths.end()) {
      paths.push_back(p);
    }
  };
  if (c.calibration_path) add(*c.calibration_path);
  for (const SetSpec& set : c.sets) {
    add(set.imu_path);
    for (const TpsFileSpec& t : set.tps) add(t.path);
  }
  return paths;
}

RunInfo MakeRunInfo(const Campaign& c) {
  RunInfo run;
  run.program = std::string("azt ") + AZT_VERSION_STRING;
  run.utc_time = UtcNowIso8601();
  run.command_line = InvocationLine();
  run.campaign_path = c.path;
  for (const std::string& p : CampaignInputPaths(c)) {
    run.inputs.push_back(DigestFile(p));
  }
  return run;
}

// `--out DIR` owns its folder: after a run, the files of azt process's own
// names (the fixed ones below and the plot stems with their extensions)
// that this run did not write are removed, so that a folder never mixes
// two runs (e.g. covariance.csv of a batch run beside an euler1d report).
// Files of other names are never touched.
void RemoveStaleOutputs(const std::string& dir,
                        const std::vector<std::string>& written_names) {
  static const char* const kFixed[] = {
      "report.txt",     "result.json",         "report.html",
      "covariance.csv", "covariance.json",     "gama-local.xml",
      "jag3d-directions.txt"};
  static const char* const kPlotStems[] = {"heading", "offsets", "loops"};
  static const char* const kPlotExtensions[] = {".dat", ".gp", ".png", ".svg",
                                                ".gnuplot.log"};
  std::vector<std::string> own(std::begin(kFixed), std::end(kFixed));
  for (const char* stem : kPlotStems) {
    for (const char* ext : kPlotExtensions) {
      own.push_back(std::string(stem) + ext);
    }
  }
  for (const std::string& name : own) {
    if (std::find(written_names.begin(), written_names.end(), name) !=
        written_names.end()) {
      continue;
    }
    std::error_code ec;
    const std::filesystem::path p = std::filesystem::path(dir) / name;
    if (std::filesystem::is_regular_file(p, ec)) {
      std::filesystem::remove(p, ec);
      if (ec) {
        throw InputError(p.string(), 0,
                         "cannot remove the file of an earlier run: " +
                             ec.message());
      }
    }
  }
}

std::string FileName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

void MakeDir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError(dir, 0,
                     "cannot create the output folder: " + ec.message());
  }
}

// The figures of apps/azt/plots.h: heading (Fig. 5 left), offsets (Fig. 5
// right, flagged transfers marked), loops (Fig. 7).
// Writes the plots and report.html (with the plots' SVGs inline); returns
// the names of the files written.
std::vector<std::string> WritePlotsAndHtml(const std::string& dir,
                                           const ProcessResult& r,
                                           const ReportUnits units,
                                           const RunInfo& run,
                                           const std::string& report_text) {
  const std::vector<PlotResult> plots =
      WriteProcessPlots(dir, r, AngleFormat(units));
  ReportPlots("process", dir, plots);
  std::vector<std::string> names;
  std::vector<HtmlFigure> figures;
  std::string note;
  for (const PlotResult& p : plots) {
    if (!p.data_path.empty()) names.push_back(FileName(p.data_path));
    if (!p.script_path.empty()) names.push_back(FileName(p.script_path));
    if (!p.note.empty()) note = p.note;
    for (const std::string& image : p.images) {
      names.push_back(FileName(image));
      const std::filesystem::path path(image);
      if (path.extension() != ".svg") continue;
      HtmlFigure f;
      f.name = path.stem().string();
      f.caption = f.name == "heading"
                      ? "Heading change since the start of each set (paper "
                        "Fig. 5, left)"
                  : f.name == "offsets"
                      ? "Orientation offset of every transfer minus the mean "
                        "of its direction, bars +-sigma; flagged transfers "
                        "marked (paper Fig. 5, right)"
                  : f.name == "loops"
                      ? "Closed-loop misclosures with +-sigma (paper Fig. 7)"
                      : f.name;
      std::ifstream in(image, std::ios::binary);
      std::ostringstream svg;
      svg << in.rdbuf();
      f.svg = svg.str();
      figures.push_back(f);
    }
  }
  WriteFileAtomically(
      dir + "/report.html",
      ProcessReportHtml(run, r, report_text, figures, note, units));
  names.push_back("report.html");
  return names;
}

int RunProcess(const std::vector<std::string>& positional) {
  if (positional.size() != 1) {
    throw UsageError{"'process' takes one campaign file"};
  }
  CampaignProcessOptions options;
  if (!FLAGS_method.empty()) {
    Method m;
    if (!ParseMethod(FLAGS_method, &m)) {
      throw UsageError{"--method must be euler1d, euler3d or batch, not '" +
                       FLAGS_method + "'"};
    }
    options.method = m;
  }
  ReportUnits units;
  if (!ParseReportUnits(FLAGS_units, &units)) {
    throw UsageError{"--units must be gon or deg, not '" + FLAGS_units + "'"};
  }
  const ExportChoice export_choice = ParseExport(FLAGS_export);
  if (export_choice.named && FLAGS_out.empty()) {
    throw UsageError{"--export writes into the --out folder; give --out DIR"};
  }
  options.process = ProcessOptionsFromFlags();
  // The inputs' SHA-256 (every log: ~14 % of a batch run of the 10-set
  // shaft, benchmarks/README.md) on a second thread while the campaign is
  // processed; the run's time stamp is still taken after processing.
  std::future<RunInfo> run_info = std::async(std::launch::async, [&]() {
    return MakeRunInfo(LoadCampaign(positional[0]));
  });
  const ProcessResult result = ProcessCampaignFile(positional[0], options);
  RunInfo run = run_info.get();
  run.utc_time = UtcNowIso8601();
  std::ostringstream report;
  WriteRunHeader(run, report);
  WriteProcessReport(result, report, units);
  if (!result.AllSetsOk()) {
    // Bad input: the report says why, and no file is written.
    std::cout << report.str();
    std::cerr << "azt process: " << result.failed_sets.size()
              << " set(s) failed; see the report (no output files written)\n";
    return kExitBadInput;
  }
  // Everything is computed before the first file is written.
  nlohmann::json result_json = ProcessResultToJson(result);
  result_json["run"] = RunInfoToJson(run);
  const std::string json = result_json.dump(2) + "\n";
  std::vector<OutFile> files;
  if (!FLAGS_out.empty()) {
    std::string section;
    files = BuildExports(positional[0], result, export_choice, &section);
    report << section;
    files.insert(files.begin(),
                 {{"report.txt", report.str()}, {"result.json", json}});
  }
  std::cout << report.str();
  if (!FLAGS_out.empty()) MakeDir(FLAGS_out);
  if (!FLAGS_json.empty()) WriteFileAtomically(FLAGS_json, json);
  for (const OutFile& f : files) {
    WriteFileAtomically(FLAGS_out + "/" + f.name, f.content);
  }
  if (!FLAGS_out.empty()) {
    std::vector<std::string> written =
        WritePlotsAndHtml(FLAGS_out, result, units, run, report.str());
    for (const OutFile& f : files) written.push_back(f.name);
    RemoveStaleOutputs(FLAGS_out, written);
  }
  if (result.ModelRejected()) {
    std::cerr << "azt process: results written, model rejected (exit status "
                 "3); the status at the top of the report says why\n";
    return kExitModelRejected;
  }
  return kExitOk;
}

}  // namespace

extern const Command kProcessCommand = {
    "process",
    "process CAMPAIGN.yaml [--method euler1d|euler3d|batch] [--json F] "
    "[--out DIR] [--units gon|deg] [--export csv,json,gama,jag3d] "
    "[--export_datum_sigma]",
    "azimuth transfer of a campaign (Euler baseline or batch adjustment)",
    "Reads the campaign file, its IMU logs and TPS files, detects the static\n"
    "periods, aligns once per set on the first static period, integrates the\n"
    "gyros (1D per axis or 3D Euler angles, paper eq. 1) and gives per set\n"
    "the transfers between consecutive static periods with AC readings (the\n"
    "orientation offset o_B - o_A, each from its own ride), closed-loop\n"
    "misclosures, the per-direction mean and SD, and the station orientations\n"
    "of the joint combination with the known stations as datum. With\n"
    "--method batch the Ceres adjustment of all sets instead (biases, scale,\n"
    "misalignment, station orientations with covariance, global test, data\n"
    "snooping on the AC readings). Default method: the campaign's\n"
    "processing.method, else batch. Exit status 1 if any set failed (the\n"
    "others are still processed and reported on stdout; no file is written);\n"
    "3 when the results were computed and written but a model test rejected\n"
    "them (the report's status and result.json's 'status' say which).\n"
    "--out DIR writes report.txt, report.html (the same with the plots inline,\n"
    "self-contained, prints on A4), result.json, the plots and, for batch, the\n"
    "covariance export for network adjustment: covariance.csv and .json\n"
    "(station orientations and transfers with their full covariance),\n"
    "gama-local.xml (GNU Gama azimuths with <cov-mat>) and "
    "jag3d-directions.txt\n"
    "(JAG3D flat file) for the stations with a 'reference' in the campaign\n"
    "(stations: NAME: {reference: {target: POINT, hz_gon: READING}}).\n"
    "Known stations (fixed or weighted) are the datum and are not exported;\n"
    "the station covariance is conditional on the datum unless\n"
    "--export_datum_sigma includes the weighted datum's sigma\n"
    "(docs/exports.md).\n"
    "The folder belongs to the run: files of azt process's own names that an\n"
    "earlier run left and this one does not write are removed (other files\n"
    "are left alone). The report starts with a header (version, UTC time,\n"
    "command line, every input file with its size and SHA-256).\n"
    "--units deg gives the report and plots in degrees and arc seconds.",
    {"method", "json", "out", "units", "export", "export_datum_sigma",
     "outlier_threshold_deg_s",
     "lowpass_hz", "velocity_threshold_m_s", "rotation_threshold_deg_s",
     "min_static_s", "min_alignment_s"},
    &RunProcess};

}  // namespace cli
}  // namespace azt
