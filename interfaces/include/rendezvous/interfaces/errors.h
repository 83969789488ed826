// Typed errors shared by every component: bad input names its file, line and reason.
#pragma once

#include <stdexcept>
#include <string>

namespace rendezvous {

/// Base of every error the project throws for bad input or configuration.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file (or stream) could not be parsed. what() reads "FILE:LINE: REASON".
class ParseError : public Error {
 public:
  ParseError(const std::string& file, int line, const std::string& reason)
      : Error(file + ":" + std::to_string(line) + ": " + reason),
        file_(file),
        line_(line),
        reason_(reason) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  int line_;
  std::string reason_;
};

/// A file or folder could not be opened or written.
class IoError : public Error {
 public:
  using Error::Error;
};

/// A configuration value is invalid. what() names the field.
class ConfigError : public Error {
 public:
  ConfigError(const std::string& field, const std::string& reason)
      : Error(field + ": " + reason), field_(field) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

/// A problem is structurally unsolvable (disconnected graph, robot without links, ...).
class ProblemError : public Error {
 public:
  using Error::Error;
};

/// A value handed to a function cannot be used or represented: a non-finite pose, a key
/// outside its format's range, a duplicate or missing variable, sizes that disagree.
class ValueError : public Error {
 public:
  using Error::Error;
};

/// A message from another process (a DDS sample, an in-process message built from one) is
/// inconsistent: wrong lengths, non-finite values, a robot or variable it cannot name.
class MessageError : public Error {
 public:
  using Error::Error;
};

/// A numerical library failed on a well-formed problem (e.g. CHOLMOD out of memory).
class SolverError : public Error {
 public:
  using Error::Error;
};

}  // namespace rendezvous
