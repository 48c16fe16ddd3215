// SPDX-License-Identifier: Apache-2.0
// The one base of the errors stereowalk reports to its user: what went wrong is in the message
// (naming the input and the problem), what kind of thing went wrong is the kind, so a command
// line, a test or a robot's supervisor decides what to do from the kind, not from the type of
// each library's exception.
//
//   try { ... } catch (const stereowalk::Error& e) {
//     if (e.kind() == stereowalk::ErrorKind::kLink) reconnect(); else report(e.what());
//   }
#pragma once

#include <stdexcept>
#include <string>

namespace stereowalk {

enum class ErrorKind {
  kInput,        // a file's content, an option or a setting the user gave is wrong
  kIo,           // a file could not be read or written
  kCalibration,  // images that cannot be calibrated (too few boards found, a bad pattern)
  kLink,         // the serial link to the head refused a request or did not answer
};

// "input", "io", "calibration", "link".
constexpr const char* error_kind_name(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kInput: return "input";
    case ErrorKind::kIo: return "io";
    case ErrorKind::kCalibration: return "calibration";
    case ErrorKind::kLink: return "link";
  }
  return "unknown";
}

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

}  // namespace stereowalk
