#include "core/error.h"

namespace gesture {

std::string FormatLocation(const Location& where) {
  std::string out;
  if (!where.file.empty()) {
    out += where.file;
    if (where.line > 0) {
      out.append(":").append(std::to_string(where.line));
      if (where.column > 0) out.append(":").append(std::to_string(where.column));
    }
  } else if (where.line > 0) {
    out.append("line ").append(std::to_string(where.line));
  }
  if (!where.field.empty()) {
    if (!out.empty()) out += ": ";
    out += where.field;
  }
  return out;
}

static std::string Compose(const std::string& id, const std::string& message, const Location& where) {
  std::string location = FormatLocation(where);
  std::string out = "[gesture." + id + "] ";
  if (!location.empty()) out += location + ": ";
  return out + message;
}

Error::Error(std::string id, const std::string& message, Location where)
    : std::runtime_error(Compose(id, message, where)),
      id_(std::move(id)),
      message_(message),
      where_(std::move(where)) {}

}  // namespace gesture
