#include "io/gnuplot.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.h"

namespace azt {
namespace {

// gnuplot single-quoted string.
std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q += "''";  // gnuplot doubles a quote inside single quotes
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

bool PlainStem(const std::string& name) {
  if (name.empty() || name[0] == '.') return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                    (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

// A unique temporary image name in the output folder.
std::string TempImageName(const std::string& name, const char* ext) {
  static std::atomic<unsigned> counter{0};
  return "." + name + "." + std::to_string(::getpid()) + "." +
         std::to_string(counter++) + ".tmp." + ext;
}

}  // namespace

std::string GnuplotQuote(const std::string& s) { return Quote(s); }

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

bool GnuplotAvailable() {
  return std::system("command -v gnuplot >/dev/null 2>&1") == 0;
}

PlotResult WritePlot(const std::string& dir, const PlotSpec& spec) {
  if (!PlainStem(spec.name) ||
      (!spec.data_from.empty() && !PlainStem(spec.data_from))) {
    throw std::runtime_error("plot name '" + spec.name + "' / '" +
                             spec.data_from + "' is not a plain file stem");
  }
  PlotResult result;
  const std::string folder = dir.empty() ? "." : dir;
  const std::string stem = folder + "/" + spec.name;
  const std::string data_name =
      (spec.data.empty() && !spec.data_from.empty() ? spec.data_from
                                                    : spec.name) +
      ".dat";
  result.data_path = folder + "/" + data_name;
  result.script_path = stem + ".gp";
  if (data_name == spec.name + ".dat") {
    WriteFileAtomically(result.data_path, spec.data);
  }

  const std::string body = ReplaceAll(spec.commands, "$DATA", Quote(data_name));
  const std::string png_name = spec.name + ".png",
                    svg_name = spec.name + ".svg";
  std::ostringstream gp;
  gp << "# azt plot '" << spec.name << "' of " << data_name << ": run 'gnuplot "
     << spec.name << ".gp' in this folder to redraw\n"
     << "if (!exists('azt_png')) azt_png = " << Quote(png_name) << "\n"
     << "if (!exists('azt_svg')) azt_svg = " << Quote(svg_name) << "\n"
     << "set encoding utf8\n"
     << "set title " << Quote(spec.title) << " noenhanced\n"
     << "set grid\nset key noenhanced\n"
     << "set terminal pngcairo size " << spec.width_px << "," << spec.height_px
     << " font 'sans,10'\n"
     << "set output azt_png\n"
     << body << "\n"
     << "set terminal svg size " << spec.width_px << "," << spec.height_px
     << " dynamic font 'sans,10'\n"
     << "set output azt_svg\n"
     << "replot\nset output\n";
  WriteFileAtomically(result.script_path, gp.str());

  const std::string png = stem + ".png", svg = stem + ".svg";
  const std::string log = stem + ".gnuplot.log";
  if (!GnuplotAvailable()) {
    result.note =
        "gnuplot not found: data and script written, no image "
        "(install gnuplot-nox and run 'gnuplot " +
        spec.name + ".gp' in " + folder + ")";
    return result;
  }
  const std::string png_tmp = TempImageName(spec.name, "png");
  const std::string svg_tmp = TempImageName(spec.name, "svg");
  const std::string cmd = "cd " + ShellQuote(folder) + " && gnuplot -e " +
                          ShellQuote("azt_png = " + Quote(png_tmp) +
                                     "; azt_svg = " + Quote(svg_tmp)) +
                          " " + ShellQuote(spec.name + ".gp") +
                          " >/dev/null 2>" +
                          ShellQuote(spec.name + ".gnuplot.log");
  const int status = std::system(cmd.c_str());
  const std::string png_tmp_path = folder + "/" + png_tmp;
  const std::string svg_tmp_path = folder + "/" + svg_tmp;
  const bool ok =
      status == 0 && FileNonEmpty(png_tmp_path) && FileNonEmpty(svg_tmp_path);
  if (!ok) {
    std::remove(png_tmp_path.c_str());
    std::remove(svg_tmp_path.c_str());
    std::remove(png.c_str());
    std::remove(svg.c_str());
    result.note =
        status != 0
            ? "gnuplot failed on " + result.script_path + " (see " + log + ")"
            : "gnuplot wrote no image for " + result.script_path;
    return result;
  }
  std::remove(log.c_str());
  if (std::rename(png_tmp_path.c_str(), png.c_str()) != 0 ||
      std::rename(svg_tmp_path.c_str(), svg.c_str()) != 0) {
    std::remove(png_tmp_path.c_str());
    std::remove(svg_tmp_path.c_str());
    std::remove(png.c_str());
    throw std::runtime_error("cannot rename the images of " +
                             result.script_path);
  }
  result.images = {png, svg};
  return result;
}

}  // namespace azt
