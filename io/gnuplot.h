// Plots through gnuplot (Debian gnuplot-nox): the data go to a plain-text
// .dat file and the commands to a .gp script beside it, both kept so that a
// user can restyle and re-run them (`cd DIR && gnuplot NAME.gp`); gnuplot
// then renders <name>.png and <name>.svg. Without gnuplot the data and
// script are still written and the result says so.
//
// Every file appears atomically: .dat and .gp through io/atomic_file.h; the
// images are rendered to temporary names in the folder and renamed onto
// <name>.png/.svg only when gnuplot succeeded and both are non-empty. When
// gnuplot fails, no image of that name is left (an older one is removed, so
// that no stale picture sits beside new data) and its messages are kept in
// <name>.gnuplot.log.
#ifndef AZT_IO_GNUPLOT_H_
#define AZT_IO_GNUPLOT_H_

#include <string>
#include <vector>

namespace azt {

// True when a gnuplot executable is on the PATH.
bool GnuplotAvailable();

// s as a gnuplot single-quoted string ('it''s').
std::string GnuplotQuote(const std::string& s);

// s as a POSIX shell single-quoted string ('it'\''s'): the gnuplot call
// here and the command line azt echoes in its reports.
std::string ShellQuote(const std::string& s);

struct PlotSpec {
  // File stem in the output folder: <name>.dat/.gp/.png/.svg. Letters,
  // digits, '_', '-' and '.' only (it is also used in shell commands).
  std::string name;
  std::string title;
  // The .dat content (columns, '#' comments, two blank lines between
  // blocks for gnuplot's `index`). Empty: draw from <data_from>.dat, the
  // data file of another plot in the same folder, written before.
  std::string data;
  std::string data_from;
  // gnuplot commands after terminal/output/title are set, e.g.
  // "set xlabel 'time (s)'\nplot $DATA using 1:2 with lines". The token
  // $DATA is replaced by the quoted name of the data file (relative: the
  // script runs in the output folder).
  std::string commands;
  int width_px = 1000;
  int height_px = 650;
};

struct PlotResult {
  std::string data_path;
  std::string script_path;
  std::vector<std::string> images;  // written PNG/SVG paths
  std::string note;                 // why no image was drawn, if none
};

// Writes <dir>/<name>.dat (unless data_from) and .gp and, when gnuplot is
// there, renders PNG (width x height) and SVG. Throws std::runtime_error
// when the files cannot be written or the name is not a plain file stem;
// a gnuplot failure is reported in PlotResult::note.
PlotResult WritePlot(const std::string& dir, const PlotSpec& spec);

}  // namespace azt

#endif  // AZT_IO_GNUPLOT_H_
