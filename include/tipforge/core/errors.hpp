#pragma once
/// \file
/// Typed errors of tipforge. Each carries the process exit code of docs/architecture.md
/// ("Errors and exit codes"): 2 for bad input or I/O, 3 when an algorithm could not meet its contract.

#include <stdexcept>
#include <string>

namespace tipforge {

/// Base class of every error tipforge throws on purpose.
class Error : public std::runtime_error {
 public:
  /// \param message one clear sentence naming the file, the field and what was expected.
  /// \param exit_code process exit code the CLI returns for this error.
  Error(const std::string& message, int exit_code) : std::runtime_error(message), exit_code_(exit_code) {}
  /// Exit code for this error (docs/architecture.md, "Errors and exit codes").
  [[nodiscard]] int exit_code() const noexcept { return exit_code_; }

 private:
  int exit_code_;
};

/// Bad input: an unreadable or malformed mesh, a wrong job key, an impossible parameter (exit 2).
class InvalidInput : public Error {
 public:
  explicit InvalidInput(const std::string& message) : Error(message, 2) {}
};

/// A file could not be read or written (exit 2).
class IoError : public Error {
 public:
  explicit IoError(const std::string& message) : Error(message, 2) {}
};

/// An algorithm could not meet its contract, e.g. a solid failed validation (exit 3).
class SolverError : public Error {
 public:
  explicit SolverError(const std::string& message) : Error(message, 3) {}
};

}  // namespace tipforge
