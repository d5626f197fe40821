// The result of `azt process` for people (a text report: per set, per
// transfer, summary, settings) and for programs (the JSON of SPEC 5).
// Gon and mgon appear only here, at the edge.
#ifndef AZT_ESTIMATOR_PROCESS_REPORT_H_
#define AZT_ESTIMATOR_PROCESS_REPORT_H_

#include <ostream>

#include <nlohmann/json.hpp>

#include "estimator/result.h"

namespace azt {

void WriteProcessReport(const ProcessResult& result, std::ostream& out);

// SPEC 5 `process`: method; stations -> name -> orientation_gon,
// sigma_mgon (0 fixed); transfers (set, from, to, orientation_offset_gon,
// sigma_mgon); plus sets, loops, summary, failed_sets, settings.
nlohmann::json ProcessResultToJson(const ProcessResult& result);

}  // namespace azt

#endif  // AZT_ESTIMATOR_PROCESS_REPORT_H_
