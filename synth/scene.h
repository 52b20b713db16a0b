// A scene: everything qmocap-synth needs to render one benchmark sequence.
// The YAML form is documented key by key in scenes/README.md; ParseScene is
// strict (unknown keys, wrong types, non-finite numbers are errors naming the
// file, the key and the line).
//
// Colours are display (sRGB-like) values in [0, 1]; the renderer linearises
// them with gamma 2.2, lights in linear space and encodes with the camera's
// gamma (effects.gamma).
#ifndef QMOCAP_SYNTH_SCENE_H_
#define QMOCAP_SYNTH_SCENE_H_

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tracker/model/camera.h"
#include "tracker/model/dof.h"
#include "tracker/model/model.h"

namespace qmocap::synth {

struct Light {
  // Direction from the person towards the light, world (body) frame.
  Eigen::Vector3d direction{-0.35, 0.6, 1.0};
  Eigen::Vector3d colour{1.0, 0.97, 0.92};
  double intensity = 0.85;
};

struct Lighting {
  Eigen::Vector3d ambient_colour{1.0, 1.0, 1.0};
  double ambient = 0.35;
  Light key;
  double specular = 0.15;   // Blinn-Phong weight
  double shininess = 24.0;  // Blinn-Phong exponent
};

enum class Pattern { kPlain, kStripes, kChecks, kNoise };

// The surface of one part: a procedural texture in two colours.
struct Material {
  Pattern pattern = Pattern::kPlain;
  Eigen::Vector3d colour_a{0.5, 0.5, 0.5};
  Eigen::Vector3d colour_b{0.3, 0.3, 0.3};
  double scale_m = 0.04;    // stripe width, check size or noise feature size
  double roughness = 0.06;  // amplitude of a fine fabric/skin grain, 0 = none
  // Fields left to FillRandomAppearance (drawn from the seed).
  bool random_pattern = true;
  bool random_colours = true;
};

// Per part materials (PartId order). Fields marked random are drawn from the
// seed by FillRandomAppearance.
struct Appearance {
  std::array<Material, kNumParts> parts;
};

// Procedural clutter: counts are per 640x480 image and scale with the area.
struct ClutterOptions {
  double density = 1.0;  // multiplies every count below
  int polygons = 40;
  int lines = 60;
  int ellipses = 25;
  int texts = 12;
  int texture_patches = 10;  // high-frequency patches (checks, dots, stripes)
  bool gradient = true;      // a smooth two-colour gradient underneath
};

enum class BackgroundType { kPlain, kClutter, kImage };

struct Background {
  BackgroundType type = BackgroundType::kClutter;
  Eigen::Vector3d colour{0.55, 0.55, 0.52};  // plain colour, clutter base
  ClutterOptions clutter;
  std::string image;        // absolute path for kImage
  double brightness = 1.0;  // multiplies the background before exposure
};

struct Prop {
  std::string file;  // absolute path to OBJ/PLY/glTF
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // world, metres
  Eigen::Vector3d rotation_deg = Eigen::Vector3d::Zero();  // XYZ Euler
  double scale = 1.0;
  std::optional<Eigen::Vector3d> colour;  // else the file's diffuse colour
  // Motion (a distractor): position + amplitude * sin(2 pi t / period + phase)
  Eigen::Vector3d amplitude = Eigen::Vector3d::Zero();
  double period_s = 4.0;
  double phase = 0.0;
  double spin_deg_per_s = 0.0;  // about the prop's vertical axis
};

struct Effects {
  double exposure = 1.0;     // linear gain before encoding
  double gamma = 2.2;        // the camera's encoding gamma (2.2: neutral)
  double noise_sigma = 0.0;  // Gaussian noise, 8-bit levels
  int blur_samples = 1;      // motion blur sub-frames (1 = off)
  double shutter = 0.5;  // fraction of the frame interval the shutter is open
  int jpeg_quality = 0;  // 0 = off, else re-encode through JPEG at 1..100
};

// One DOF of a scripted motion: a keyframe curve (monotone cubic through the
// keys, held constant outside them) plus sinusoids, or the base value.
struct Sinusoid {
  double amplitude = 0.0;  // radians
  double period_s = 1.0;
  double phase = 0.0;  // radians
};

struct DofScript {
  std::vector<double> key_times_s;
  std::vector<double> key_values;  // radians
  std::vector<Sinusoid> sines;
};

struct ScriptedMotion {
  Pose initial = Pose::Zero();  // also the value of DOFs with no script
  std::array<DofScript, kNumDofs> dofs;
};

// Which BVH joints drive the model: joint centres of one arm.
struct ArmMapping {
  std::string shoulder;
  std::string elbow;
  std::string wrist;
  int line = 0;  // of the mapping in the scene file, for messages
};

struct BvhMotion {
  std::string file;  // absolute path
  // No `mapping` (or `mapping: auto`) in the scene: the arms' joints are
  // detected from the clip's hierarchy and names (bvh_mapping.h) and `arms`
  // is unused; `root` stays empty (BodyRootJoint, bvh_mapping.h).
  bool auto_mapping = false;
  int mapping_line = 0;            // of `mapping` (or `motion`), for messages
  std::array<ArmMapping, 2> arms;  // indexed by Side
  std::string root;  // joint below the shoulders ("": BodyRootJoint)
  int root_line = 0;
  double start_s = 0.0;
  double end_s = -1.0;  // < 0: to the end of the clip
  double speed = 1.0;   // playback speed factor
};

enum class MotionType { kScripted, kBvh };

struct Motion {
  MotionType type = MotionType::kScripted;
  ScriptedMotion scripted;
  BvhMotion bvh;
};

struct Scene {
  std::string file;  // where it was read from ("" when built in code)
  std::string name;
  std::string description;
  std::uint64_t seed = 1;
  double fps = 15.0;
  int frames = 150;
  Camera camera = Camera::Default(640, 480);  // carries the image size
  Model model;
  Lighting lighting;
  Appearance appearance;
  Background background;
  std::vector<Prop> props;
  Effects effects;
  Motion motion;

  // Throws InputError naming `file` and the field.
  void Check() const;
};

// Reads and checks a scene file. Relative paths inside it (BVH, props, images)
// are relative to the scene file's folder.
Scene LoadScene(const std::string& path);

// Returns `appearance` with every field marked random drawn from `seed`
// (sleeve colours and patterns, shirt, skin tone), deterministically. Sleeve
// colours avoid skin hues so that the hands stay the only skin-coloured limbs.
Appearance ResolveAppearance(const Appearance& appearance, std::uint64_t seed);

}  // namespace qmocap::synth

#endif  // QMOCAP_SYNTH_SCENE_H_
