// Plots through gnuplot (Debian gnuplot-nox): the data go to a plain-text
// .dat file and the commands to a .gp script beside it, both kept so that a
// user can restyle and re-run them; gnuplot then renders <name>.png and
// <name>.svg. Without gnuplot the data and script are still written and
// the result says so.
#ifndef AZT_IO_GNUPLOT_H_
#define AZT_IO_GNUPLOT_H_

#include <string>
#include <vector>

namespace azt {

// True when a gnuplot executable is on the PATH.
bool GnuplotAvailable();

struct PlotSpec {
  std::string name;   // file stem in the output folder: <name>.dat/.gp/.png/.svg
  std::string title;
  std::string data;   // the .dat content (columns, blank lines between blocks)
  // gnuplot commands after terminal/output/title are set, e.g.
  // "set xlabel 'time (s)'\nplot '$DATA' using 1:2 with lines". The token
  // $DATA is replaced by the quoted path of the data file.
  std::string commands;
};

struct PlotResult {
  std::string data_path;
  std::string script_path;
  std::vector<std::string> images;  // written PNG/SVG paths
  std::string note;                 // why no image was drawn, if none
};

// Writes <dir>/<name>.dat and .gp and, when gnuplot is there, renders PNG
// (1000x650) and SVG. Throws std::runtime_error when the files cannot be
// written; a gnuplot failure is reported in PlotResult::note.
PlotResult WritePlot(const std::string& dir, const PlotSpec& spec);

}  // namespace azt

#endif  // AZT_IO_GNUPLOT_H_
