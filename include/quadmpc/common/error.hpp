#pragma once
// Bad user input (file, command line) as opposed to bugs (asserts) and solver outcomes
// (status values). The command line turns an InputError into one line and exit status 2.
#include <stdexcept>
#include <string>

namespace quadmpc {

/// Bad input, with where it was found. what() is the full one-line message:
/// "file:line:column: key.path: what is wrong (expected ..., got ...)".
class InputError : public std::runtime_error {
 public:
  InputError(std::string source, int line, int column, std::string key_path, std::string message)
      : std::runtime_error(Format(source, line, column, key_path, message)),
        source_(std::move(source)), line_(line), column_(column),
        key_path_(std::move(key_path)), message_(std::move(message)) {}

  const std::string& source() const { return source_; }  ///< file name or "<command line>"
  int line() const { return line_; }                      ///< 1-based, 0 if unknown
  int column() const { return column_; }                  ///< 1-based, 0 if unknown
  const std::string& key_path() const { return key_path_; }
  const std::string& message() const { return message_; }

 private:
  static std::string Format(const std::string& source, int line, int column,
                            const std::string& key_path, const std::string& message) {
    std::string s = source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
    if (!key_path.empty()) s += key_path + ": ";
    return s + message;
  }
  std::string source_;
  int line_ = 0, column_ = 0;
  std::string key_path_, message_;
};

}  // namespace quadmpc
