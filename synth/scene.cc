#include "synth/scene.h"

#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "tracker/model/error.h"
#include "tracker/model/model_io.h"
#include "tracker/model/yaml_util.h"

namespace qmocap::synth {
namespace {

namespace fs = std::filesystem;

// --- small strict readers on top of YamlMap --------------------------------

double FiniteDouble(YamlMap& m, const std::string& key, double fallback) {
  if (!m.Has(key)) return fallback;
  const double v = m.RequiredDouble(key);
  if (!std::isfinite(v)) m.Fail(key, "must be a finite number");
  return v;
}

double PositiveDouble(YamlMap& m, const std::string& key, double fallback) {
  const double v = FiniteDouble(m, key, fallback);
  if (!(v > 0.0)) m.Fail(key, "must be > 0, got " + std::to_string(v));
  return v;
}

double NonNegativeDouble(YamlMap& m, const std::string& key, double fallback) {
  const double v = FiniteDouble(m, key, fallback);
  if (v < 0.0) m.Fail(key, "must be >= 0, got " + std::to_string(v));
  return v;
}

Eigen::Vector3d Vec3(YamlMap& m, const std::string& key,
                     const Eigen::Vector3d& fallback) {
  if (!m.Has(key)) return fallback;
  const std::vector<double> v = m.Doubles(key, 3);
  for (double x : v) {
    if (!std::isfinite(x)) m.Fail(key, "must hold finite numbers");
  }
  return {v[0], v[1], v[2]};
}

Eigen::Vector3d Colour(YamlMap& m, const std::string& key,
                       const Eigen::Vector3d& fallback) {
  const Eigen::Vector3d c = Vec3(m, key, fallback);
  if ((c.array() < 0.0).any() || (c.array() > 1.0).any()) {
    m.Fail(key, "colour components must be in [0, 1]");
  }
  return c;
}

// A path relative to the scene file's folder; must exist.
std::string ExistingPath(YamlMap& m, const std::string& key,
                         const fs::path& base) {
  const std::string text = m.RequiredString(key);
  fs::path p(text);
  if (p.is_relative()) p = base / p;
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) {
    m.Fail(key, "no such file: " + p.lexically_normal().string());
  }
  return p.lexically_normal().string();
}

// Reports a problem at one element of a list.
[[noreturn]] void FailAt(const YamlMap& m, const std::string& key,
                         const YAML::Node& node, const std::string& message) {
  const int line = LineOf(node);
  const std::string path = m.path().empty() ? key : m.path() + "." + key;
  throw InputError(m.file() + (line > 0 ? ":" + std::to_string(line) : ""),
                   "key '" + path + "'", message);
}

// --- sections ---------------------------------------------------------------

Lighting ParseLighting(YamlMap m) {
  Lighting l;
  l.ambient = NonNegativeDouble(m, "ambient", l.ambient);
  l.ambient_colour = Colour(m, "ambient_colour", l.ambient_colour);
  l.specular = NonNegativeDouble(m, "specular", l.specular);
  l.shininess = PositiveDouble(m, "shininess", l.shininess);
  YamlMap key = m.Map("key");
  l.key.direction = Vec3(key, "direction", l.key.direction);
  if (l.key.direction.norm() < 1e-9) key.Fail("direction", "must be non-zero");
  l.key.colour = Colour(key, "colour", l.key.colour);
  l.key.intensity = NonNegativeDouble(key, "intensity", l.key.intensity);
  key.CheckNoUnknownKeys();
  m.CheckNoUnknownKeys();
  return l;
}

Pattern ParsePattern(YamlMap& m, const std::string& key) {
  const std::string p = m.RequiredString(key);
  if (p == "plain") return Pattern::kPlain;
  if (p == "stripes") return Pattern::kStripes;
  if (p == "checks") return Pattern::kChecks;
  if (p == "noise") return Pattern::kNoise;
  m.Fail(key, "must be one of plain, stripes, checks, noise; got '" + p + "'");
}

void ParseMaterial(YamlMap m, Material* mat) {
  if (m.Has("pattern")) {
    mat->pattern = ParsePattern(m, "pattern");
    mat->random_pattern = false;
  }
  if (m.Has("colour")) {
    mat->colour_a = Colour(m, "colour", mat->colour_a);
    mat->colour_b = mat->colour_a * 0.6;
    mat->random_colours = false;
  }
  if (m.Has("colour2")) {
    if (!m.Has("colour")) m.Fail("colour2", "needs 'colour' as well");
    mat->colour_b = Colour(m, "colour2", mat->colour_b);
  }
  mat->scale_m = PositiveDouble(m, "scale", mat->scale_m);
  mat->roughness = NonNegativeDouble(m, "roughness", mat->roughness);
  m.CheckNoUnknownKeys();
}

Appearance ParseAppearance(YamlMap m) {
  Appearance a;
  // Defaults: the head and hands are skin, everything else clothing.
  for (int p :
       {Index(PartId::kHead), Index(PartId::kRHand), Index(PartId::kLHand)}) {
    a.parts[p].pattern = Pattern::kPlain;
    a.parts[p].random_pattern = false;
    a.parts[p].roughness = 0.03;
  }
  if (m.Has("skin")) {
    const Eigen::Vector3d skin = Colour(m, "skin", {0.8, 0.6, 0.5});
    for (int p :
         {Index(PartId::kHead), Index(PartId::kRHand), Index(PartId::kLHand)}) {
      a.parts[p].colour_a = skin;
      a.parts[p].colour_b = skin * 0.85;
      a.parts[p].random_colours = false;
    }
  }
  if (m.Has("shirt")) ParseMaterial(m.Map("shirt"), &a.parts[0]);
  for (Side s : kSides) {
    const std::string key = s == Side::kRight ? "right_sleeve" : "left_sleeve";
    if (!m.Has(key)) continue;
    Material sleeve = a.parts[Index(UpperArm(s))];
    ParseMaterial(m.Map(key), &sleeve);
    a.parts[Index(UpperArm(s))] = sleeve;
    a.parts[Index(Forearm(s))] = sleeve;
  }
  for (int p = 0; p < kNumParts; ++p) {
    const std::string key(kPartNames[p]);
    if (m.Has(key)) ParseMaterial(m.Map(key), &a.parts[p]);
  }
  m.CheckNoUnknownKeys();
  return a;
}

Background ParseBackground(YamlMap m, const fs::path& base) {
  Background b;
  if (m.Has("type")) {
    const std::string t = m.RequiredString("type");
    if (t == "plain") {
      b.type = BackgroundType::kPlain;
    } else if (t == "clutter") {
      b.type = BackgroundType::kClutter;
    } else if (t == "image") {
      b.type = BackgroundType::kImage;
    } else {
      m.Fail("type", "must be one of plain, clutter, image; got '" + t + "'");
    }
  }
  b.colour = Colour(m, "colour", b.colour);
  b.brightness = NonNegativeDouble(m, "brightness", b.brightness);
  if (b.type == BackgroundType::kImage) {
    b.image = ExistingPath(m, "image", base);
  }
  YamlMap c = m.Map("clutter");
  ClutterOptions& o = b.clutter;
  o.density = NonNegativeDouble(c, "density", o.density);
  auto count = [&](const char* key, int* v) {
    *v = c.Int(key, *v);
    if (*v < 0) c.Fail(key, "must be >= 0");
  };
  count("polygons", &o.polygons);
  count("lines", &o.lines);
  count("ellipses", &o.ellipses);
  count("texts", &o.texts);
  count("texture_patches", &o.texture_patches);
  o.gradient = c.Bool("gradient", o.gradient);
  c.CheckNoUnknownKeys();
  m.CheckNoUnknownKeys();
  return b;
}

std::vector<Prop> ParseProps(YamlMap& scene, const fs::path& base) {
  std::vector<Prop> props;
  const YAML::Node list = scene.Node("props");
  if (!list) return props;
  if (!list.IsSequence()) FailAt(scene, "props", list, "must be a list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!list[i].IsMap()) {
      FailAt(scene, "props[" + std::to_string(i) + "]", list[i],
             "must be a mapping");
    }
    YamlMap m(list[i], scene.file(), "props[" + std::to_string(i) + "]");
    Prop p;
    p.file = ExistingPath(m, "file", base);
    p.position = Vec3(m, "position", p.position);
    p.rotation_deg = Vec3(m, "rotation_deg", p.rotation_deg);
    p.scale = PositiveDouble(m, "scale", p.scale);
    if (m.Has("colour")) p.colour = Colour(m, "colour", {0.5, 0.5, 0.5});
    YamlMap mo = m.Map("motion");
    p.amplitude = Vec3(mo, "amplitude", p.amplitude);
    p.period_s = PositiveDouble(mo, "period_s", p.period_s);
    p.phase = FiniteDouble(mo, "phase", p.phase);
    p.spin_deg_per_s = FiniteDouble(mo, "spin_deg_per_s", p.spin_deg_per_s);
    mo.CheckNoUnknownKeys();
    m.CheckNoUnknownKeys();
    props.push_back(p);
  }
  return props;
}

Effects ParseEffects(YamlMap m) {
  Effects e;
  e.exposure = PositiveDouble(m, "exposure", e.exposure);
  e.gamma = PositiveDouble(m, "gamma", e.gamma);
  e.noise_sigma = NonNegativeDouble(m, "noise_sigma", e.noise_sigma);
  e.jpeg_quality = m.Int("jpeg_quality", e.jpeg_quality);
  if (e.jpeg_quality < 0 || e.jpeg_quality > 100) {
    m.Fail("jpeg_quality", "must be in [0, 100] (0 = off)");
  }
  YamlMap blur = m.Map("motion_blur");
  e.blur_samples = blur.Int("samples", e.blur_samples);
  if (e.blur_samples < 1 || e.blur_samples > 64) {
    blur.Fail("samples", "must be in [1, 64]");
  }
  e.shutter = FiniteDouble(blur, "shutter", e.shutter);
  if (e.shutter < 0.0 || e.shutter > 1.0) {
    blur.Fail("shutter", "must be in [0, 1]");
  }
  blur.CheckNoUnknownKeys();
  m.CheckNoUnknownKeys();
  return e;
}

// Reads a mapping {dof_name: value} into `pose` (scaled by `unit`).
void ParsePoseMap(YamlMap m, double unit, Pose* pose) {
  for (const std::string& key : m.Keys()) {
    const std::optional<int> dof = DofIndex(key);
    if (!dof) m.Fail(key, "is not a DOF name");
    (*pose)[*dof] = FiniteDouble(m, key, 0.0) * unit;
  }
  m.CheckNoUnknownKeys();
}

DofScript ParseDofScript(YamlMap m, double unit) {
  DofScript d;
  const YAML::Node keys = m.Node("keyframes");
  if (keys) {
    if (!keys.IsSequence() || keys.size() == 0) {
      FailAt(m, "keyframes", keys, "must be a non-empty list of [t_s, value]");
    }
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const std::string where = "keyframes[" + std::to_string(i) + "]";
      const YAML::Node k = keys[i];
      if (!k.IsSequence() || k.size() != 2) {
        FailAt(m, where, k, "must be a pair [t_s, value]");
      }
      double t = 0.0, v = 0.0;
      try {
        t = k[0].as<double>();
        v = k[1].as<double>();
      } catch (const YAML::Exception&) {
        FailAt(m, where, k, "must hold two numbers");
      }
      if (!std::isfinite(t) || !std::isfinite(v)) {
        FailAt(m, where, k, "must hold finite numbers (got NaN or inf)");
      }
      if (!d.key_times_s.empty() && t <= d.key_times_s.back()) {
        FailAt(m, where, k, "times must be strictly increasing");
      }
      d.key_times_s.push_back(t);
      d.key_values.push_back(v * unit);
    }
  }
  const YAML::Node sines = m.Node("sines");
  if (sines) {
    if (!sines.IsSequence()) FailAt(m, "sines", sines, "must be a list");
    for (std::size_t i = 0; i < sines.size(); ++i) {
      const std::string where = "sines[" + std::to_string(i) + "]";
      if (!sines[i].IsMap()) FailAt(m, where, sines[i], "must be a mapping");
      YamlMap s(sines[i], m.file(),
                (m.path().empty() ? "" : m.path() + ".") + where);
      Sinusoid sin;
      sin.amplitude = FiniteDouble(s, "amplitude", 0.0) * unit;
      sin.period_s = PositiveDouble(s, "period_s", 1.0);
      sin.phase = FiniteDouble(s, "phase", 0.0) * unit;
      s.CheckNoUnknownKeys();
      d.sines.push_back(sin);
    }
  }
  m.CheckNoUnknownKeys();
  return d;
}

ArmMapping ParseArmMapping(YamlMap m) {
  ArmMapping a;
  a.line = LineOf(m.node());
  a.shoulder = m.RequiredString("shoulder");
  a.elbow = m.RequiredString("elbow");
  a.wrist = m.RequiredString("wrist");
  m.CheckNoUnknownKeys();
  return a;
}

Motion ParseMotion(YamlMap m, const fs::path& base) {
  Motion motion;
  const std::string type = m.String("type", "scripted");
  if (type == "scripted") {
    motion.type = MotionType::kScripted;
  } else if (type == "bvh") {
    motion.type = MotionType::kBvh;
  } else {
    m.Fail("type", "must be scripted or bvh; got '" + type + "'");
  }
  const std::string units = m.String("units", "rad");
  double unit = 1.0;
  if (units == "deg") {
    unit = M_PI / 180.0;
  } else if (units != "rad") {
    m.Fail("units", "must be rad or deg; got '" + units + "'");
  }
  if (m.Has("initial")) {
    ParsePoseMap(m.Map("initial"), unit, &motion.scripted.initial);
  }
  if (motion.type == MotionType::kScripted) {
    YamlMap dofs = m.Map("dofs");
    for (const std::string& key : dofs.Keys()) {
      const std::optional<int> dof = DofIndex(key);
      if (!dof) dofs.Fail(key, "is not a DOF name");
      motion.scripted.dofs[*dof] = ParseDofScript(dofs.Map(key), unit);
    }
    dofs.CheckNoUnknownKeys();
  } else {
    BvhMotion& b = motion.bvh;
    b.file = ExistingPath(m, "file", base);
    const YAML::Node node = m.Node("mapping");
    if (!node || node.IsNull() ||
        (node.IsScalar() && node.Scalar() == "auto")) {
      b.auto_mapping = true;
      b.mapping_line = LineOf(node ? node : m.node());
    } else if (node.IsMap()) {
      YamlMap mapping = m.Map("mapping");
      b.mapping_line = LineOf(node);
      b.arms[0] = ParseArmMapping(mapping.Map("right"));
      b.arms[1] = ParseArmMapping(mapping.Map("left"));
      b.root = mapping.String("root", "");
      b.root_line = LineOf(mapping.node());
      mapping.CheckNoUnknownKeys();
    } else {
      m.Fail("mapping",
             "must be 'auto' or {right: {shoulder, elbow, wrist}, left: "
             "{...}, root: ...}");
    }
    b.start_s = NonNegativeDouble(m, "start_s", b.start_s);
    b.end_s = FiniteDouble(m, "end_s", b.end_s);
    if (b.end_s >= 0.0 && b.end_s <= b.start_s) {
      m.Fail("end_s", "must be > start_s (or < 0 for the clip's end)");
    }
    b.speed = PositiveDouble(m, "speed", b.speed);
  }
  m.CheckNoUnknownKeys();
  return motion;
}

std::uint32_t Hash32(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdULL;
  x ^= x >> 33;
  return static_cast<std::uint32_t>(x);
}

Eigen::Vector3d HsvToRgb(double h, double s, double v) {
  h = std::fmod(h, 360.0) / 60.0;
  const int i = static_cast<int>(h);
  const double f = h - i, p = v * (1 - s), q = v * (1 - s * f),
               t = v * (1 - s * (1 - f));
  switch (i) {
    case 0:
      return {v, t, p};
    case 1:
      return {q, v, p};
    case 2:
      return {p, v, t};
    case 3:
      return {p, q, v};
    case 4:
      return {t, p, v};
    default:
      return {v, p, q};
  }
}

}  // namespace

void Scene::Check() const {
  const std::string src = file.empty() ? "scene" : file;
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw InputError(src, "fps", "must be > 0");
  }
  if (frames < 1) throw InputError(src, "frames", "must be >= 1");
  camera.Check(src);
  model.Check(src);
  if (camera.width > 8192 || camera.height > 8192) {
    throw InputError(src, "size", "at most 8192 pixels a side");
  }
  if (!(effects.gamma > 0.0))
    throw InputError(src, "effects.gamma", "must be > 0");
  if (effects.blur_samples < 1) {
    throw InputError(src, "effects.motion_blur.samples", "must be >= 1");
  }
}

Scene LoadScene(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path);
  if (!root.IsMap()) {
    throw InputError(path, "", "a scene file must be a YAML mapping");
  }
  YamlMap m(root, path);
  const fs::path base = fs::path(path).parent_path();
  Scene s;
  s.file = path;
  s.name = m.String("name", fs::path(path).stem().string());
  s.description = m.String("description", "");
  s.seed = m.Uint64("seed", s.seed);
  s.fps = PositiveDouble(m, "fps", s.fps);
  s.frames = m.Int("frames", s.frames);
  if (s.frames < 1) m.Fail("frames", "must be >= 1");
  int width = 640, height = 480;
  if (m.Has("size")) {
    const std::vector<double> size = m.Doubles("size", 2);
    if (!(size[0] >= 1 && size[1] >= 1) || size[0] != std::floor(size[0]) ||
        size[1] != std::floor(size[1]) || size[0] > 8192 || size[1] > 8192) {
      m.Fail("size", "must be two positive integers [width, height] <= 8192");
    }
    width = static_cast<int>(size[0]);
    height = static_cast<int>(size[1]);
  }
  if (m.Has("camera")) {
    s.camera = ParseCamera(m.Map("camera"));
    if (m.Has("size")) s.camera = RescaleCamera(s.camera, width, height);
  } else {
    s.camera = Camera::Default(width, height);
  }
  if (m.Has("model")) s.model = ParseModel(m.Map("model"));
  s.lighting = ParseLighting(m.Map("lighting"));
  s.appearance = ParseAppearance(m.Map("appearance"));
  s.background = ParseBackground(m.Map("background"), base);
  s.props = ParseProps(m, base);
  s.effects = ParseEffects(m.Map("effects"));
  s.motion = ParseMotion(m.Map("motion"), base);
  m.CheckNoUnknownKeys();
  s.Check();
  return s;
}

Appearance ResolveAppearance(const Appearance& appearance, std::uint64_t seed) {
  Appearance a = appearance;
  std::mt19937_64 rng(seed ^ 0xa99e4a4ceULL);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // Clothing hues avoid the skin band (about 0-50 degrees at mid saturation)
  // unless desaturated, so the hand-colour cue stays meaningful.
  auto cloth = [&]() {
    double hue = 60.0 + 290.0 * u(rng);  // 60..350 degrees
    double sat = 0.35 + 0.55 * u(rng);
    double val = 0.3 + 0.6 * u(rng);
    if (u(rng) < 0.2) sat = 0.05 * u(rng);  // greys, black, white
    return HsvToRgb(hue, sat, val);
  };
  const Eigen::Vector3d skin = [&] {
    const double tone = u(rng);  // light to dark
    return Eigen::Vector3d(0.93 - 0.45 * tone, 0.72 - 0.40 * tone,
                           0.60 - 0.35 * tone);
  }();
  const std::array<Pattern, 4> patterns = {Pattern::kPlain, Pattern::kStripes,
                                           Pattern::kChecks, Pattern::kNoise};
  // Sleeves: both parts of one arm share the draw.
  for (int p = 0; p < kNumParts; ++p) {
    Material& m = a.parts[p];
    const auto arm = ArmOf(static_cast<PartId>(p));
    const bool skin_part = p == Index(PartId::kHead) ||
                           p == Index(PartId::kRHand) ||
                           p == Index(PartId::kLHand);
    if (arm && p == Index(Forearm(*arm)) &&
        appearance.parts[p].random_colours &&
        appearance.parts[Index(UpperArm(*arm))].random_colours) {
      const Material& upper = a.parts[Index(UpperArm(*arm))];
      m.colour_a = upper.colour_a;
      m.colour_b = upper.colour_b;
      if (m.random_pattern &&
          appearance.parts[Index(UpperArm(*arm))].random_pattern) {
        m.pattern = upper.pattern;
        m.scale_m = upper.scale_m;
      }
      m.random_colours = m.random_pattern = false;
      continue;
    }
    if (m.random_colours) {
      if (skin_part) {
        m.colour_a = skin;
        m.colour_b = skin * 0.85;
      } else {
        m.colour_a = cloth();
        m.colour_b =
            u(rng) < 0.5 ? cloth() : Eigen::Vector3d(m.colour_a * 0.55);
      }
    }
    if (m.random_pattern && !skin_part) {
      m.pattern = patterns[Hash32(rng()) % patterns.size()];
      m.scale_m = 0.015 + 0.04 * u(rng);
    }
    m.random_colours = m.random_pattern = false;
  }
  return a;
}

}  // namespace qmocap::synth
