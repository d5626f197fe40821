// report.html of `azt process --out`: the content of report.txt for a
// surveyor's file, as one self-contained HTML page (no scripts, no external
// styles, fonts or images; the plots inline as SVG) that opens in any
// browser and prints on A4. Order as in the text report: the header (which
// program, when, the command line, every input file with its size and
// SHA-256), the status of the model tests with every finding, the summary
// (station orientations, transfers, the adjustment's tests), the figures,
// then the complete text report as the per-set details.
#ifndef AZT_ESTIMATOR_REPORT_REPORT_HTML_H_
#define AZT_ESTIMATOR_REPORT_REPORT_HTML_H_

#include <string>
#include <vector>

#include "estimator/report/process_report.h"
#include "estimator/result.h"

namespace azt {

// One figure: a caption and the SVG document as gnuplot wrote it.
struct HtmlFigure {
  std::string name;     // file stem, e.g. "heading"
  std::string caption;  // e.g. "Heading change of every set (paper Fig. 5)"
  std::string svg;      // the whole SVG file; empty: not drawn
};

// `report_text` is report.txt as written (it becomes the details section).
// `figures_note` says why there are no figures when `figures` is empty
// (e.g. gnuplot missing); it may be empty.
std::string ProcessReportHtml(const RunInfo& run, const ProcessResult& result,
                              const std::string& report_text,
                              const std::vector<HtmlFigure>& figures,
                              const std::string& figures_note,
                              ReportUnits units = ReportUnits::kGon);

// Escapes &, <, >, " and ' for HTML text and attribute values.
std::string HtmlEscape(const std::string& text);

// An SVG file made fit to sit inline in an HTML page: the XML prolog and
// DOCTYPE dropped, every id and reference to it prefixed with `id_prefix`
// (several gnuplot figures on one page use the same ids).
std::string InlineSvg(const std::string& svg, const std::string& id_prefix);

}  // namespace azt

#endif  // AZT_ESTIMATOR_REPORT_REPORT_HTML_H_
