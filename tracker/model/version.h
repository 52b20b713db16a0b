#ifndef QMOCAP_TRACKER_MODEL_VERSION_H_
#define QMOCAP_TRACKER_MODEL_VERSION_H_

namespace qmocap {
inline constexpr char kVersion[] = "0.1.0";
}  // namespace qmocap

#endif  // QMOCAP_TRACKER_MODEL_VERSION_H_
