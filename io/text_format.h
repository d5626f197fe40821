// printf-style formatting into a std::string: the one number formatter of
// the messages, reports and files (a value in the format the reader of that
// text expects, e.g. "%.5f" gon, "%.2f" s, "%.12g" for files read back).
#ifndef AZT_IO_TEXT_FORMAT_H_
#define AZT_IO_TEXT_FORMAT_H_

#include <string>

namespace azt {

// The text std::printf(format, ...) would print, of any length. The format
// is checked against the arguments at compile time.
std::string StrPrintf(const char* format, ...)
    __attribute__((format(printf, 1, 2)));

// s as a double-quoted YAML scalar ("a \"b\" c"), for the YAML files azt
// writes (campaign, calibration).
std::string YamlQuoted(const std::string& s);

}  // namespace azt

#endif  // AZT_IO_TEXT_FORMAT_H_
