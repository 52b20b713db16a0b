// Pose tables: groundtruth.csv and estimate.csv share one layout,
//   frame,r_shoulder_flex,r_shoulder_abd,...,l_elbow_flex
//   0,0.1,...
// one row per frame, radians, numbers written shortest round-trip so a value
// read back is bit-identical.
#ifndef QMOCAP_TRACKER_MODEL_POSE_CSV_H_
#define QMOCAP_TRACKER_MODEL_POSE_CSV_H_

#include <string>
#include <vector>

#include "tracker/model/dof.h"

namespace qmocap {

struct PoseTable {
  std::vector<int> frames;  // strictly increasing frame indices
  std::vector<Pose> poses;  // poses[i] belongs to frames[i]
};

// Strict reader: the header must be exactly `frame` and the 8 DOF names;
// every value finite, frames strictly increasing. Throws InputError naming the
// file, the line and the column.
PoseTable ReadPoseCsv(const std::string& path);

// Writes to a temporary name in the same folder, then renames.
void WritePoseCsv(const std::string& path, const PoseTable& table);

// The shortest text that reads back to exactly `value`.
std::string FormatDouble(double value);
// Parses a whole string as a finite double; nullopt otherwise.
std::optional<double> ParseDouble(std::string_view text);

}  // namespace qmocap

#endif  // QMOCAP_TRACKER_MODEL_POSE_CSV_H_
