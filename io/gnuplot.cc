#include "io/gnuplot.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "io/atomic_file.h"

namespace azt {
namespace {

std::string Quote(const std::string& path) {
  std::string q = "'";
  for (char c : path) {
    if (c == '\'') {
      q += "''";  // gnuplot doubles a quote inside single quotes
    } else {
      q += c;
    }
  }
  return q + "'";
}

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

std::string ReplaceAll(std::string s, const std::string& from,
                       const std::string& to) {
  for (size_t pos = s.find(from); pos != std::string::npos;
       pos = s.find(from, pos + to.size())) {
    s.replace(pos, from.size(), to);
  }
  return s;
}

bool FileNonEmpty(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  return f.good() && f.tellg() > 0;
}

}  // namespace

bool GnuplotAvailable() {
  return std::system("command -v gnuplot >/dev/null 2>&1") == 0;
}

PlotResult WritePlot(const std::string& dir, const PlotSpec& spec) {
  PlotResult result;
  const std::string stem = dir + "/" + spec.name;
  result.data_path = stem + ".dat";
  result.script_path = stem + ".gp";
  WriteFileAtomically(result.data_path, spec.data);

  const std::string body =
      ReplaceAll(spec.commands, "$DATA", Quote(result.data_path));
  std::ostringstream gp;
  gp << "# azt plot '" << spec.name << "': run 'gnuplot " << spec.name
     << ".gp' to redraw\n"
     << "set encoding utf8\n"
     << "set title " << Quote(spec.title) << " noenhanced\n"
     << "set grid\nset key noenhanced\n";
  const std::string png = stem + ".png", svg = stem + ".svg";
  gp << "set terminal pngcairo size 1000,650 font 'sans,10'\n"
     << "set output " << Quote(png) << "\n"
     << body << "\n"
     << "set terminal svg size 1000,650 dynamic font 'sans,10'\n"
     << "set output " << Quote(svg) << "\n"
     << "replot\nset output\n";
  WriteFileAtomically(result.script_path, gp.str());

  if (!GnuplotAvailable()) {
    result.note = "gnuplot not found: data and script written, no image "
                  "(install gnuplot-nox and run 'gnuplot " +
                  result.script_path + "')";
    return result;
  }
  const std::string cmd =
      "gnuplot " + ShellQuote(result.script_path) + " 2>" +
      ShellQuote(stem + ".gnuplot.log");
  const int status = std::system(cmd.c_str());
  if (status != 0) {
    result.note = "gnuplot failed on " + result.script_path + " (see " +
                  stem + ".gnuplot.log)";
    return result;
  }
  std::remove((stem + ".gnuplot.log").c_str());
  for (const std::string& image : {png, svg}) {
    if (FileNonEmpty(image)) result.images.push_back(image);
  }
  if (result.images.empty()) result.note = "gnuplot wrote no image";
  return result;
}

}  // namespace azt
