// Which kind of input a file is, told from its content (never from its
// name): the first 64 KiB are examined.
//   KVH binary A/B  a header FE 81 FF 55/56 whose message CRC is valid
//   KVH CSV         a text line naming gyro and accel columns, with commas
//   GSI-8 / GSI-16  a line of GSI words ('*' first for GSI-16)
//   campaign YAML   a YAML mapping with the keys 'sets' and 'stations'
//   TPS text        lines of 3-5 fields: station, time, Hz [, V [, face]]
#ifndef AZT_IO_FILE_KIND_H_
#define AZT_IO_FILE_KIND_H_

#include <string>

namespace azt {

enum class FileKind {
  kUnknown,
  kKvhCsv,
  kKvhBinaryA,
  kKvhBinaryB,
  kTpsText,
  kGsi8,
  kGsi16,
  kCampaignYaml,
};

const char* FileKindName(FileKind kind);

// Throws InputError when the file cannot be opened.
FileKind DetectFileKind(const std::string& path);

}  // namespace azt

#endif  // AZT_IO_FILE_KIND_H_
