#include "io/file_kind.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "io/errors.h"
#include "io/imu_log.h"
#include "io/kvh_binary.h"

namespace azt {
namespace {

constexpr size_t kProbeBytes = 64 << 10;

std::string Lower(std::string s) {
  for (char& c : s)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool IsGsiWordStart(const std::string& line, size_t i, size_t n) {
  if (line.size() < i + 7 + n) return false;
  for (size_t k = 0; k < 2; ++k) {
    if (!std::isdigit(static_cast<unsigned char>(line[i + k]))) return false;
  }
  return line[i + 6] == '+' || line[i + 6] == '-';
}

bool LooksLikeTpsLine(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> f;
  std::string tok;
  while (in >> tok) f.push_back(tok);
  if (f.size() < 3 || f.size() > 5) return false;
  for (size_t k = 1; k < f.size(); ++k) {
    char* end = nullptr;
    std::strtod(f[k].c_str(), &end);
    if (end == f[k].c_str() || *end != '\0') return false;
  }
  return true;
}

// A line recognisably meant as TPS text though not a valid one: 3 to 8
// fields when commas, semicolons and blanks all separate, the second
// starting like a number (a decimal comma, a typo inside a number, an extra
// word at the end, comma-separated values).
bool LooksMeantAsTpsLine(const std::string& line) {
  std::vector<std::string> f;
  std::string tok;
  for (char c : line) {
    if (std::isspace(static_cast<unsigned char>(c)) || c == ',' || c == ';') {
      if (!tok.empty()) f.push_back(tok);
      tok.clear();
    } else {
      tok += c;
    }
  }
  if (!tok.empty()) f.push_back(tok);
  if (f.size() < 3 || f.size() > 8) return false;
  const char c = f[1][0];
  return std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' ||
         c == '.';
}

}  // namespace

bool StripUtf8Bom(std::string* line) {
  if (line->size() >= 3 && line->compare(0, 3, "\xEF\xBB\xBF") == 0) {
    line->erase(0, 3);
    return true;
  }
  return false;
}

std::string UtcTimeText(double unix_time_s) {
  if (!(std::isfinite(unix_time_s) && unix_time_s > 1e8 &&
        unix_time_s < 1e11)) {
    return "";
  }
  const std::time_t whole = static_cast<std::time_t>(std::floor(unix_time_s));
  const double frac = unix_time_s - static_cast<double>(whole);
  std::tm tm{};
  gmtime_r(&whole, &tm);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%04d-%02d-%02d %02d:%02d:%04.1f UTC",
                tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour,
                tm.tm_min, std::min(59.9, tm.tm_sec + frac));
  return buf;
}

const char* FileKindName(FileKind kind) {
  switch (kind) {
    case FileKind::kUnknown:
      return "unknown";
    case FileKind::kKvhCsv:
      return "KVH 1750 CSV log";
    case FileKind::kKvhBinaryA:
      return "KVH 1750 binary log, format A";
    case FileKind::kKvhBinaryB:
      return "KVH 1750 binary log, format B";
    case FileKind::kTpsText:
      return "TPS readings, plain text";
    case FileKind::kGsi8:
      return "Leica GSI-8";
    case FileKind::kGsi16:
      return "Leica GSI-16";
    case FileKind::kCampaignYaml:
      return "campaign YAML";
  }
  return "?";
}

FileKind DetectFileKind(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(path, 0,
                     "cannot open: " + std::string(std::strerror(errno)));
  std::vector<char> buf(kProbeBytes);
  in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
  buf.resize(static_cast<size_t>(in.gcount()));
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(buf.data());

  // Binary: the first valid message within the probe.
  for (size_t i = 0; i + 4 <= buf.size(); ++i) {
    ImuLogKind k;
    if (bytes[i] == 0xFE && IsValidKvhMessage(bytes + i, buf.size() - i, &k)) {
      return k == ImuLogKind::kKvhBinaryA ? FileKind::kKvhBinaryA
                                          : FileKind::kKvhBinaryB;
    }
  }
  for (char c : buf) {
    if (c == '\0') return FileKind::kUnknown;  // binary, but not KVH
  }

  std::string text(buf.begin(), buf.end());
  StripUtf8Bom(&text);
  std::istringstream lines(text);
  std::string line;
  int gsi8 = 0, gsi16 = 0, tps = 0, tps_meant = 0, other = 0;
  bool csv = false;
  while (std::getline(lines, line)) {
    while (!line.empty() &&
           std::isspace(static_cast<unsigned char>(line.back())))
      line.pop_back();
    if (line.empty()) continue;
    const std::string lower = Lower(line);
    if (lower.find("gyro") != std::string::npos &&
        lower.find("accel") != std::string::npos &&
        lower.find_first_of(",;\t") != std::string::npos) {
      csv = true;
      break;
    }
    if (line[0] == '*' && IsGsiWordStart(line, 1, 16)) {
      ++gsi16;
    } else if (IsGsiWordStart(line, 0, 8) && line[0] != '#') {
      ++gsi8;
    } else {
      std::string content = line.substr(0, line.find('#'));
      if (content.find_first_not_of(" \t") == std::string::npos) continue;
      if (LooksLikeTpsLine(content)) {
        ++tps;
      } else if (LooksMeantAsTpsLine(content)) {
        ++tps_meant;
      } else {
        ++other;
      }
    }
  }
  if (csv) return FileKind::kKvhCsv;
  if (gsi16 > 0 && gsi16 >= gsi8 && other == 0 && tps == 0)
    return FileKind::kGsi16;
  if (gsi8 > 0 && other == 0 && tps == 0) return FileKind::kGsi8;
  if (tps > 0 && other == 0 && tps_meant == 0) return FileKind::kTpsText;
  try {
    const YAML::Node root = YAML::Load(text);
    if (root.IsMap() && root["sets"] && root["stations"]) {
      return FileKind::kCampaignYaml;
    }
  } catch (const YAML::Exception&) {
  }
  // Recognisably meant as one kind, with some bad lines: its reader will
  // name them (file:line:column) rather than the file being refused.
  const int gsi = gsi8 + gsi16;
  const int tps_like = tps + tps_meant;
  if (gsi > 0 && gsi > tps_like && gsi >= other) {
    return gsi16 >= gsi8 ? FileKind::kGsi16 : FileKind::kGsi8;
  }
  if (tps_like > 0 && tps_like >= other && tps_like > gsi) {
    return FileKind::kTpsText;
  }
  return FileKind::kUnknown;
}

}  // namespace azt
