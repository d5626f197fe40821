#include "estimator/result.h"

#include <cstdio>

namespace azt {

const char* FindingSeverityName(FindingSeverity severity) {
  switch (severity) {
    case FindingSeverity::kNote:
      return "note";
    case FindingSeverity::kWarning:
      return "warning";
    case FindingSeverity::kModelRejected:
      return "model rejected";
  }
  return "unknown";
}

std::string ReadingPlace(const std::string& source_file, int source_line,
                         double time_s) {
  char t[48];
  std::snprintf(t, sizeof(t), "t = %.2f s", time_s);
  if (source_file.empty()) return t;
  std::string place = source_file;
  if (source_line > 0) place += ":" + std::to_string(source_line);
  return place + ", " + t;
}

std::vector<Finding> ProcessResult::AllFindings() const {
  std::vector<Finding> all;
  for (const SetResult& s : sets) {
    all.insert(all.end(), s.findings.begin(), s.findings.end());
  }
  all.insert(all.end(), findings.begin(), findings.end());
  return all;
}

bool ProcessResult::ModelRejected() const {
  for (const Finding& f : AllFindings()) {
    if (f.severity == FindingSeverity::kModelRejected) return true;
  }
  return false;
}

}  // namespace azt
