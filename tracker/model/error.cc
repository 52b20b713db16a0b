#include "tracker/model/error.h"

namespace qmocap {
namespace {

std::string Compose(const std::string& file, const std::string& field,
                    const std::string& message) {
  std::string out;
  if (!file.empty()) out += file + ": ";
  if (!field.empty()) out += field + ": ";
  return out + message;
}

}  // namespace

InputError::InputError(const std::string& file, const std::string& field,
                       const std::string& message)
    : std::runtime_error(Compose(file, field, message)),
      file_(file),
      field_(field) {}

InputError::InputError(const std::string& message)
    : std::runtime_error(message) {}

}  // namespace qmocap
