// Errors of bad input: every one names the file, the line (1-based, 0 when
// it concerns the whole file), the column where it helps, and what was
// expected. The command line turns an InputError into one message and exit
// status 1. Library code never calls exit().
#ifndef AZT_IO_ERRORS_H_
#define AZT_IO_ERRORS_H_

#include <stdexcept>
#include <string>

namespace azt {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string message, int column = 0)
      : std::runtime_error(Format(file, line, column, message)),
        file_(std::move(file)),
        line_(line),
        column_(column),
        message_(std::move(message)) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  // The message without the "file:line:" prefix.
  const std::string& message() const { return message_; }

 private:
  static std::string Format(const std::string& file, int line, int column,
                            const std::string& message) {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    if (column > 0) s += ":" + std::to_string(column);
    return s + ": " + message;
  }

  std::string file_;
  int line_;
  int column_;
  std::string message_;
};

}  // namespace azt

#endif  // AZT_IO_ERRORS_H_
