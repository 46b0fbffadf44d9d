// Module core: errors with stable ids and locations, JSON helpers, emotions, atomic files, paths, subprocesses, SIGINT.
// Errors with a stable id and a location, shared by every module.
//
// Usage:
//   throw gesture::Error("clip.limit", "joint 'neck_pitch' value 0.9 exceeds upper limit 0.6",
//                        {.file = "animations/joy_high.json", .line = 12, .field = "tracks[0].keys[3].value"});
// what() reads: "[gesture.clip.limit] animations/joy_high.json:12: tracks[0].keys[3].value: joint ..."
// Tests pin ids and messages, so ids never change once published.
#pragma once

#include <stdexcept>
#include <string>

namespace gesture {

// Where a problem was found. Every part is optional; empty parts are left out of the message.
struct Location {
  std::string file;   // path as the user gave it
  int line = 0;       // 1-based, 0 = unknown
  int column = 0;     // 1-based, 0 = unknown
  std::string field;  // JSON pointer-like path or a field name
};

std::string FormatLocation(const Location& where);

class Error : public std::runtime_error {
 public:
  Error(std::string id, const std::string& message, Location where = {});

  // Stable identifier such as "clip.limit" (printed as "[gesture.clip.limit]").
  const std::string& id() const { return id_; }
  const Location& where() const { return where_; }
  // The message without id and location.
  const std::string& message() const { return message_; }

 private:
  std::string id_;
  std::string message_;
  Location where_;
};

}  // namespace gesture
