#pragma once
// Errors raised by hot. Every error names what was wrong and, for input files, the file and line.
#include <stdexcept>
#include <string>

namespace hot {

// Base class of all errors thrown by the library. what() is a complete, user-readable message.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Malformed or unreadable input. what() reads "FILE:LINE: message" (":LINE" omitted when line <= 0).
class InputError : public Error {
 public:
  InputError(const std::string& file, long line, const std::string& message)
      : Error(format(file, line, message)), file_(file), line_(line) {}
  const std::string& file() const { return file_; }
  long line() const { return line_; }

 private:
  static std::string format(const std::string& file, long line, const std::string& message) {
    std::string out;
    out.reserve(file.size() + message.size() + 24);
    out.append(file);
    if (line > 0) out.append(":").append(std::to_string(line));
    out.append(": ").append(message);
    return out;
  }
  std::string file_;
  long line_;
};

// A request's option out of range or not one of its choices (a usage error: `hot` exits with 2, as for an
// option it cannot parse). what() names the option: "method: expected cvt, odt or hot, got 'x'".
class OptionError : public Error {
 public:
  using Error::Error;
};

// Geometry the algorithms refuse: degenerate or inverted simplices, NaN coordinates, ...
class GeometryError : public Error {
 public:
  using Error::Error;
};

}  // namespace hot
