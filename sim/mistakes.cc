#include "sim/mistakes.h"

#include <cctype>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "io/atomic_file.h"
#include "io/errors.h"
#include "io/text_format.h"
#include "models/angle.h"
#include "models/imu_noise.h"

namespace azt {
namespace {

std::vector<std::string> ReadLines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot read the simulated file");
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

void WriteLines(const std::string& path, const std::vector<std::string>& l) {
  std::string out;
  for (const std::string& s : l) out += s + "\n";
  WriteFileAtomically(path, out);
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> f;
  std::string cur;
  for (char ch : s) {
    if (ch == sep) {
      f.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  f.push_back(cur);
  return f;
}

// The KVH CSV of io/log_writer.h: data rows are
// time,sequence,gx,gy,gz (deg/s),ax,ay,az (g),temperature,status.
void RewriteImu(const ScenarioMistakes& m, double rate_hz,
                const std::string& path) {
  std::vector<std::string> lines = ReadLines(path);
  double gyro_factor = 1.0;
  if (m.gyro_units == "rad_s_as_deg_s") gyro_factor = kPi / 180.0;
  if (m.gyro_units == "deg_s_as_rad_s") gyro_factor = 180.0 / kPi;
  if (m.gyro_units == "delta_as_rate") gyro_factor = 1.0 / rate_hz;
  const double accel_factor =
      m.accel_units == "m_s2_as_g" ? kStandardGravityMPerS2 : 1.0;
  for (std::string& line : lines) {
    if (line.empty() || !(std::isdigit(static_cast<unsigned char>(line[0])) ||
                          line[0] == '-'))
      continue;
    std::vector<std::string> f = Split(line, ',');
    if (f.size() < 8) continue;
    for (int k = 0; k < 3; ++k) {
      double g = std::stod(f[2 + k]) * gyro_factor;
      if (k == m.gyro_axis_flip) g = -g;
      f[2 + k] = StrPrintf("%.12g", g);
      f[5 + k] = StrPrintf("%.9f", std::stod(f[5 + k]) * accel_factor);
    }
    std::string out;
    for (std::size_t i = 0; i < f.size(); ++i) out += (i ? "," : "") + f[i];
    line = out;
  }
  WriteLines(path, lines);
}

}  // namespace

std::vector<std::string> ApplyMistakes(const Scenario& scenario,
                                       const std::string& out_dir,
                                       const SimulationResult& result) {
  const ScenarioMistakes& m = scenario.mistakes;
  std::vector<std::string> done;
  if (!m.any()) return done;
  const bool imu = !m.gyro_units.empty() || !m.accel_units.empty() ||
                   m.gyro_axis_flip >= 0;
  for (std::size_t k = 0; k < result.sets.size(); ++k) {
    const SimulatedSet& set = result.sets[k];
    const int set_number = static_cast<int>(k) + 1;
    if (imu) {
      RewriteImu(m, scenario.rate_hz, out_dir + "/" + set.imu_file);
      std::string what;
      if (!m.gyro_units.empty()) what += "gyro " + m.gyro_units;
      if (!m.accel_units.empty())
        what += (what.empty() ? "" : ", ") + ("accel " + m.accel_units);
      if (m.gyro_axis_flip >= 0)
        what += (what.empty() ? "" : ", ") + std::string("gyro ") +
                "xyz"[m.gyro_axis_flip] + " negated";
      done.push_back(set.imu_file + ": " + what);
    }
    if (!m.tps_degrees && !m.face_two_unreduced && m.mislabel.empty())
      continue;
    const std::string tps_path = out_dir + "/" + set.tps_file;
    std::vector<std::string> lines = ReadLines(tps_path);
    std::map<std::string, int> seen;  // readings per station so far
    bool changed = false;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      std::string& line = lines[i];
      if (line.empty() || line[0] == '#') continue;
      std::istringstream in(line);
      std::string station, time, hz, v;
      int face = 1;
      if (!(in >> station >> time >> hz >> v >> face)) continue;
      const int nth = ++seen[station];
      for (const ScenarioMislabel& g : m.mislabel) {
        if (g.set == set_number && g.station == station && g.reading == nth) {
          done.push_back(set.tps_file + ":" + std::to_string(i + 1) + ": " +
                         station + " written as " + g.as);
          station = g.as;
        }
      }
      double hz_gon = std::stod(hz), v_gon = std::stod(v);
      if (m.tps_degrees) hz_gon = GonToDeg(hz_gon), v_gon = GonToDeg(v_gon);
      line = station + " " + time + " " + StrPrintf("%.6f", hz_gon);
      if (!(m.face_two_unreduced && face == 2)) {
        line += " " + StrPrintf("%.6f", v_gon) + " " + std::to_string(face);
      }
      changed = true;
    }
    if (changed) WriteLines(tps_path, lines);
    if (m.tps_degrees) done.push_back(set.tps_file + ": Hz and V in degrees");
    if (m.face_two_unreduced)
      done.push_back(set.tps_file + ": face-II lines without V and face");
  }
  for (const ScenarioMislabel& g : m.mislabel) {
    if (g.set > static_cast<int>(result.sets.size())) {
      throw InputError(scenario.source_file, g.line,
                       "mistakes.mislabel: set " + std::to_string(g.set) +
                           " was not simulated");
    }
  }
  return done;
}

}  // namespace azt
