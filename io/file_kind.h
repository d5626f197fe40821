// Which kind of input a file is, told from its content (never from its
// name): the first 64 KiB are examined.
//   KVH binary A/B  a header FE 81 FF 55/56 whose message CRC is valid
//   KVH CSV         a text line naming gyro and accel columns, with commas
//   GSI-8 / GSI-16  a line of GSI words ('*' first for GSI-16)
//   campaign YAML   a YAML mapping with the keys 'sets' and 'stations'
//   TPS text        lines of 3-5 fields: station, time, Hz [, V [, face]];
//                   also a file that is recognisably meant as one (most of
//                   its lines start with a name followed by numbers, even if
//                   a line has a decimal comma, a typo, commas as separators
//                   or an extra word), so that the TPS reader can say which
//                   line is wrong instead of the file being refused
// A UTF-8 byte order mark at the start is ignored.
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

// Removes a UTF-8 byte order mark (EF BB BF) at the start of *line, as some
// Windows editors write it; true when there was one. Every text reader calls
// it on the first line.
bool StripUtf8Bom(std::string* line);

// "2026-12-15 20:50:12.3 UTC" for an absolute time in Unix seconds (beyond
// 1e8 s, i.e. after 1973), "" for a relative time (a log that starts at 0).
// For messages that show times beside the field book's.
std::string UtcTimeText(double unix_time_s);

}  // namespace azt

#endif  // AZT_IO_FILE_KIND_H_
