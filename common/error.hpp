// focusjet: error types shared by every module.
#pragma once

#include <stdexcept>
#include <string>

namespace fj {

/// An error in a case file, a `--set` override or another user input. The message is one line that
/// names the file, the line, the key and the allowed range. `focusjet` exits with code 2 on it.
class CaseError : public std::runtime_error {
 public:
  explicit CaseError(const std::string& msg) : std::runtime_error(msg) {}
};

/// A run that cannot continue for a physical or numerical reason (a refused time step, a NaN guard,
/// a mesh that cannot be kept). `focusjet` exits with code 3 and keeps every finished output.
class RunRefused : public std::runtime_error {
 public:
  explicit RunRefused(const std::string& msg) : std::runtime_error(msg) {}
};

/// A run that ended before reaching what it was asked to measure (a time step that collapsed, a
/// step limit). Its outputs so far are kept; status "incomplete" with the reason, exit code 3.
class RunIncomplete : public std::runtime_error {
 public:
  explicit RunIncomplete(const std::string& msg) : std::runtime_error(msg) {}
};

/// A write that failed (a full disk, a file-size limit, a removed directory). The message names
/// the file and strerror(errno); nothing partial is left under the file's final name. The run
/// ends with status "incomplete" (exit 3).
class OutputError : public std::runtime_error {
 public:
  explicit OutputError(const std::string& msg) : std::runtime_error(msg) {}
};

}  // namespace fj
