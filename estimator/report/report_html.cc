#include "estimator/report/report_html.h"

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "estimator/batch/problem.h"
#include "io/text_format.h"
#include "models/angle.h"

namespace azt {
namespace {

// The page's own style: A4 print layout, tables and a status banner whose
// colour says passed (green), warnings (amber), rejected or failed (red).
constexpr const char kStyle[] = R"css(
@page { size: A4; margin: 15mm 14mm; }
body { font-family: "DejaVu Sans", Arial, sans-serif; font-size: 10pt;
       color: #111; max-width: 190mm; margin: 0 auto; }
h1 { font-size: 15pt; margin: 0 0 4pt 0; }
h2 { font-size: 12pt; margin: 14pt 0 4pt 0; border-bottom: 1px solid #999; }
table { border-collapse: collapse; margin: 4pt 0; }
th, td { border: 1px solid #bbb; padding: 2pt 5pt; text-align: left;
         vertical-align: top; }
th { background: #eee; }
td.num { text-align: right; font-family: "DejaVu Sans Mono", monospace; }
.mono { font-family: "DejaVu Sans Mono", monospace; font-size: 8pt;
        word-break: break-all; }
.status { padding: 6pt 8pt; border: 2px solid; margin: 6pt 0; }
.status-ok { border-color: #2a7d2a; background: #eaf6ea; }
.status-warnings { border-color: #b07d00; background: #fff6dd; }
.status-rejected { border-color: #b00020; background: #fde8ea; }
.status p { margin: 0 0 3pt 0; font-weight: bold; }
.status ul { margin: 2pt 0 0 14pt; padding: 0; }
figure { margin: 8pt 0; break-inside: avoid; page-break-inside: avoid; }
figure svg { width: 100%; height: auto; }
figcaption { font-size: 9pt; color: #333; }
pre { font-size: 7.5pt; white-space: pre-wrap; word-break: break-all; }
@media print { h2 { break-after: avoid; } }
)css";

std::string ReplaceAll(std::string s, const std::string& from,
                       const std::string& to) {
  std::size_t at = 0;
  while ((at = s.find(from, at)) != std::string::npos) {
    s.replace(at, from.size(), to);
    at += to.size();
  }
  return s;
}

void WriteHeader(const RunInfo& run, std::ostream& out) {
  out << "<h1>" << HtmlEscape(run.program)
      << " &ndash; IMU-based azimuth transfer</h1>\n<table>\n"
      << "<tr><th>run (UTC)</th><td>" << HtmlEscape(run.utc_time)
      << "</td></tr>\n<tr><th>command</th><td class=\"mono\">"
      << HtmlEscape(run.command_line)
      << "</td></tr>\n<tr><th>campaign</th><td class=\"mono\">"
      << HtmlEscape(run.campaign_path) << "</td></tr>\n</table>\n";
  out << "<table>\n<tr><th>input file</th><th>bytes</th><th>SHA-256</th>"
         "</tr>\n";
  for (const FileDigest& d : run.inputs) {
    out << "<tr><td class=\"mono\">" << HtmlEscape(d.path)
        << "</td><td class=\"num\">" << d.size_bytes
        << "</td><td class=\"mono\">" << d.sha256 << "</td></tr>\n";
  }
  out << "</table>\n";
}

void WriteStatus(const ProcessResult& r, std::ostream& out) {
  const std::string code = ProcessStatusCode(r);
  const char* cls = code == "ok"         ? "status-ok"
                    : code == "warnings" ? "status-warnings"
                                         : "status-rejected";
  // The first line of the text status block says it in words.
  std::ostringstream text;
  WriteProcessStatus(r, text);
  std::istringstream lines(text.str());
  std::string first;
  std::getline(lines, first);
  out << "<div class=\"status " << cls << "\">\n<p>" << HtmlEscape(first)
      << "</p>\n";
  std::vector<std::string> items;
  for (std::string line; std::getline(lines, line);) {
    const std::size_t b = line.find_first_not_of(' ');
    if (b != std::string::npos) items.push_back(line.substr(b));
  }
  if (!items.empty()) {
    out << "<ul>\n";
    for (const std::string& item : items) {
      out << "<li>" << HtmlEscape(item) << "</li>\n";
    }
    out << "</ul>\n";
  }
  out << "</div>\n";
}

void WriteSummary(const ProcessResult& r, const AngleFormat& u,
                  std::ostream& out) {
  const std::string lu = u.large_unit, su = u.small_unit;
  out << "<h2>Station orientations ("
      << (r.batch ? "joint adjustment of all sets"
                  : "joint combination of all transfers")
      << ")</h2>\n<table>\n<tr><th>station</th><th>orientation [" << lu
      << "]</th><th>&sigma; [" << su << "]</th><th></th></tr>\n";
  for (const StationResult& st : r.stations) {
    out << "<tr><td>" << HtmlEscape(st.name) << "</td>";
    if (!st.determined) {
      out << "<td colspan=\"3\">not determined (no transfer connects it to a "
             "known station)</td></tr>\n";
      continue;
    }
    const bool fixed = st.known && st.sigma_rad == 0.0;
    out << "<td class=\"num\">"
        << StrPrintf(u.large_fmt, u.Large(st.orientation_rad))
        << "</td><td class=\"num\">"
        << (fixed ? std::string("0") : StrPrintf("%.2f", u.Small(st.sigma_rad)))
        << "</td><td>"
        << (fixed      ? "fixed datum"
            : st.known ? "known, adjusted"
                       : "estimated")
        << "</td></tr>\n";
  }
  out << "</table>\n";
  out << "<h2>Transfers (each from its own ride)</h2>\n<table>\n"
      << "<tr><th>set</th><th>from &rarr; to</th><th>offset [" << lu
      << "]</th><th>&sigma; [" << su << "]</th><th>heading change [" << lu
      << "]</th></tr>\n";
  for (const TransferResult& t : r.transfers) {
    out << "<tr><td>" << HtmlEscape(t.set) << "</td><td>" << HtmlEscape(t.from)
        << " &rarr; " << HtmlEscape(t.to) << "</td><td class=\"num\">"
        << StrPrintf(u.large_fmt, u.Large(t.orientation_offset_rad))
        << "</td><td class=\"num\">" << StrPrintf("%.2f", u.Small(t.sigma_rad))
        << "</td><td class=\"num\">"
        << StrPrintf(u.large_fmt, u.Large(t.heading_change_rad))
        << "</td></tr>\n";
  }
  out << "</table>\n";
  if (!r.summary.empty()) {
    out << "<h2>Per direction</h2>\n<table>\n<tr><th>from &rarr; to</th>"
        << "<th>n</th><th>mean offset [" << lu << "]</th><th>SD [" << su
        << "]</th></tr>\n";
    for (const DirectionSummary& d : r.summary) {
      out << "<tr><td>" << HtmlEscape(d.from) << " &rarr; " << HtmlEscape(d.to)
          << "</td><td class=\"num\">" << d.count << "</td><td class=\"num\">"
          << StrPrintf(u.large_fmt, u.Large(d.mean_rad))
          << "</td><td class=\"num\">" << StrPrintf("%.2f", u.Small(d.sd_rad))
          << "</td></tr>\n";
    }
    out << "</table>\n";
  }
  if (r.batch) {
    const batch::BatchResult& b = *r.batch;
    out << "<h2>Tests of the adjustment</h2>\n<table>\n"
        << "<tr><th>a-posteriori variance factor s0&sup2;</th><td "
           "class=\"num\">"
        << StrPrintf("%.3f", b.variance_factor) << "</td></tr>\n"
        << "<tr><th>global test (&alpha; = "
        << StrPrintf("%g", 100.0 * b.global_test.alpha)
        << " %)</th><td>&Omega; = "
        << StrPrintf("%.2f", b.global_test.statistic) << ", dof "
        << StrPrintf("%.0f", b.global_test.dof) << ", quantile "
        << StrPrintf("%.2f", b.global_test.quantile) << ": "
        << (b.global_test.passed ? "passed" : "REJECTED") << "</td></tr>\n"
        << "<tr><th>AC readings removed by data snooping</th><td "
           "class=\"num\">"
        << b.outliers.size() << "</td></tr>\n</table>\n";
  }
}

}  // namespace

std::string HtmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string InlineSvg(const std::string& svg, const std::string& id_prefix) {
  std::string s = svg;
  const std::size_t start = s.find("<svg");
  if (start == std::string::npos) return "";
  s = s.substr(start);
  for (const char* q : {"'", "\""}) {
    const std::string quote = q;
    s = ReplaceAll(s, "id=" + quote, "id=" + quote + id_prefix);
    s = ReplaceAll(s, "href=" + quote + "#", "href=" + quote + "#" + id_prefix);
  }
  s = ReplaceAll(s, "url(#", "url(#" + id_prefix);
  return s;
}

std::string ProcessReportHtml(const RunInfo& run, const ProcessResult& r,
                              const std::string& report_text,
                              const std::vector<HtmlFigure>& figures,
                              const std::string& figures_note,
                              ReportUnits units) {
  const AngleFormat u(units);
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta "
         "charset=\"utf-8\">\n<title>azt report: "
      << HtmlEscape(run.campaign_path) << "</title>\n<style>" << kStyle
      << "</style>\n</head>\n<body>\n";
  WriteHeader(run, out);
  out << "<h2>Status (method " << MethodName(r.method) << ")</h2>\n";
  WriteStatus(r, out);
  WriteSummary(r, u, out);
  out << "<h2>Figures</h2>\n";
  int drawn = 0;
  for (const HtmlFigure& f : figures) {
    if (f.svg.empty()) continue;
    const std::string inline_svg = InlineSvg(f.svg, "fig_" + f.name + "_");
    if (inline_svg.empty()) continue;
    out << "<figure id=\"figure-" << HtmlEscape(f.name) << "\">\n"
        << inline_svg << "\n<figcaption>" << HtmlEscape(f.caption)
        << "</figcaption>\n</figure>\n";
    ++drawn;
  }
  if (drawn == 0) {
    out << "<p>No figures"
        << (figures_note.empty() ? std::string(".")
                                 : ": " + HtmlEscape(figures_note))
        << "</p>\n";
  }
  out << "<h2>Details (report.txt)</h2>\n<pre>" << HtmlEscape(report_text)
      << "</pre>\n</body>\n</html>\n";
  return out.str();
}

}  // namespace azt
