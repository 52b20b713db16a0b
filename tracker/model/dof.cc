#include "tracker/model/dof.h"

namespace qmocap {

std::optional<int> DofIndex(std::string_view name) {
  for (int i = 0; i < kNumDofs; ++i) {
    if (kDofNames[i] == name) return i;
  }
  return std::nullopt;
}

std::optional<int> PartIndex(std::string_view name) {
  for (int i = 0; i < kNumParts; ++i) {
    if (kPartNames[i] == name) return i;
  }
  return std::nullopt;
}

}  // namespace qmocap
