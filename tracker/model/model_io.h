// YAML forms of the model and the camera, documented in docs/model.md and
// docs/sequence-format.md. Every key is optional and defaults to the adult
// model of model.h / the default camera.
//
// Model:
//   shoulder_half_width: 0.20
//   torso: {top: 0.04, length: 0.55, radius0: 0.15, radius1: 0.13, aspect:
//   0.65} head:  {neck: 0.05, length: 0.23, radius0: 0.075, aspect: 1.25} arms:
//   # both arms; right_arm / left_arm override
//     upper_arm: {length: 0.29, radius0: 0.05, radius1: 0.04}
//     forearm:   {length: 0.26, radius0: 0.04, radius1: 0.03}
//     hand:      {length: 0.18, radius0: 0.032, radius1: 0.024, shape: cone}
//   limits: {r_elbow_flex: [0.0, 2.6], ...}   # radians
//   fixed: [l_shoulder_flex, ...]
//   rest_pose: {r_elbow_flex: 0.3, ...}        # radians, others 0
//
// Camera:
//   width: 640
//   height: 480
//   K: [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]    # or fx, fy, cx, cy
//   camera_from_world: {rotation: [[...], [...], [...]], translation: [x, y,
//   z]} # or look_at: {eye: [x, y, z], target: [x, y, z], up: [0, 1, 0]}
#ifndef QMOCAP_TRACKER_MODEL_MODEL_IO_H_
#define QMOCAP_TRACKER_MODEL_MODEL_IO_H_

#include <yaml-cpp/yaml.h>

#include <string>

#include "tracker/model/camera.h"
#include "tracker/model/model.h"
#include "tracker/model/yaml_util.h"

namespace qmocap {

// Parse; throw InputError naming the file, key and line. Unknown keys are
// errors. The result has passed Check().
Model ParseModel(YamlMap map);
Camera ParseCamera(YamlMap map);

Model LoadModelFile(const std::string& path);
Camera LoadCameraFile(const std::string& path);

// Emit as a YAML mapping (the value of the current key of `out`), full
// precision, readable back by Parse*.
void EmitModel(const Model& model, YAML::Emitter* out);
void EmitCamera(const Camera& camera, YAML::Emitter* out);

}  // namespace qmocap

#endif  // QMOCAP_TRACKER_MODEL_MODEL_IO_H_
