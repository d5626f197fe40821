// The result of `azt process` for people (a text report: per set, per
// transfer, summary, settings) and for programs (the JSON of docs/results.md).
// Gon and mgon appear only here, at the edge.
#ifndef AZT_ESTIMATOR_REPORT_PROCESS_REPORT_H_
#define AZT_ESTIMATOR_REPORT_PROCESS_REPORT_H_

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "estimator/result.h"
#include "io/sha256.h"

namespace azt {

// Angle units of the text report and plots (`azt process --units`): gon
// with mgon for small quantities (the default, docs/conventions.md), or degrees with
// arc seconds (1 mgon = 3.24 arcsec). The JSON keeps gon/mgon (docs/results.md).
enum class ReportUnits { kGon, kDeg };
// "gon" | "deg"; false otherwise.
bool ParseReportUnits(const std::string& name, ReportUnits* units);

// Conversion and names of one ReportUnits at the edge.
struct AngleFormat {
  explicit AngleFormat(ReportUnits units);
  double Large(double rad) const;  // gon or deg
  double Small(double rad) const;  // mgon or arcsec
  const char* large_unit;          // "gon" | "deg"
  const char* small_unit;          // "mgon" | "arcsec"
  const char* large_fmt;           // "%.5f" | "%.6f": 0.01 mgon | 0.004 arcsec
  ReportUnits units;
};

// What produced a report, for its header: the program and version, when
// (UTC), the command line, the campaign file and every input file with its
// size and SHA-256, so that a filed report can be tied to its data.
struct RunInfo {
  std::string program;       // "azt 0.1.0"
  std::string utc_time;      // "2026-12-15T21:30:05Z"
  std::string command_line;  // as typed, arguments quoted where needed
  std::string campaign_path;
  std::vector<FileDigest> inputs;  // campaign first, then as processed
};

// The header block of report.txt.
void WriteRunHeader(const RunInfo& run, std::ostream& out);
// result.json's "run": program, utc_time, command_line, campaign, inputs
// (path, size_bytes, sha256).
nlohmann::json RunInfoToJson(const RunInfo& run);

// "ok" (every model test passed), "warnings" (passed, with warnings),
// "model_rejected" (a Finding of kModelRejected: exit status 3) or
// "failed" (a set could not be processed: exit status 1).
const char* ProcessStatusCode(const ProcessResult& result);

// The status block at the top of the report: one line saying whether the
// model tests passed, then every finding, rejections first.
void WriteProcessStatus(const ProcessResult& result, std::ostream& out);

// Findings as a JSON array of {severity, check, set, station, where,
// message}.
nlohmann::json FindingsToJson(const std::vector<Finding>& findings);

void WriteProcessReport(const ProcessResult& result, std::ostream& out,
                        ReportUnits units = ReportUnits::kGon);

// docs/results.md `process`: method; stations -> name -> orientation_gon,
// sigma_mgon (0 fixed); status (code, model_rejected, exit_status,
// findings); transfers (set, from, to, orientation_offset_gon,
// sigma_mgon); plus sets, loops, summary, failed_sets, settings.
nlohmann::json ProcessResultToJson(const ProcessResult& result);

}  // namespace azt

#endif  // AZT_ESTIMATOR_REPORT_PROCESS_REPORT_H_
