#include "io/file_kind.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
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

}  // namespace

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

  const std::string text(buf.begin(), buf.end());
  std::istringstream lines(text);
  std::string line;
  int gsi8 = 0, gsi16 = 0, tps = 0, other = 0;
  bool csv = false;
  while (std::getline(lines, line)) {
    while (!line.empty() &&
           std::isspace(static_cast<unsigned char>(line.back())))
      line.pop_back();
    if (line.empty()) continue;
    const std::string lower = Lower(line);
    if (lower.find("gyro") != std::string::npos &&
        lower.find("accel") != std::string::npos &&
        lower.find(',') != std::string::npos) {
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
      } else {
        ++other;
      }
    }
  }
  if (csv) return FileKind::kKvhCsv;
  if (gsi16 > 0 && gsi16 >= gsi8 && other == 0 && tps == 0)
    return FileKind::kGsi16;
  if (gsi8 > 0 && other == 0 && tps == 0) return FileKind::kGsi8;
  if (tps > 0 && other == 0) return FileKind::kTpsText;
  try {
    const YAML::Node root = YAML::Load(text);
    if (root.IsMap() && root["sets"] && root["stations"]) {
      return FileKind::kCampaignYaml;
    }
  } catch (const YAML::Exception&) {
  }
  return FileKind::kUnknown;
}

}  // namespace azt
