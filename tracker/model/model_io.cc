#include "tracker/model/model_io.h"

#include <string>

#include "tracker/model/error.h"

namespace qmocap {
namespace {

void ParsePartDims(YamlMap map, bool has_radius1, PartDims* d,
                   ShapeType* shape) {
  d->length = map.Double("length", d->length);
  d->radius0 = map.Double("radius0", d->radius0);
  if (has_radius1) d->radius1 = map.Double("radius1", d->radius1);
  d->aspect = map.Double("aspect", d->aspect);
  if (shape) {
    const std::string s =
        map.String("shape", *shape == ShapeType::kCone ? "cone" : "ellipsoid");
    if (s == "cone") {
      *shape = ShapeType::kCone;
    } else if (s == "ellipsoid") {
      *shape = ShapeType::kEllipsoid;
    } else {
      map.Fail("shape", "must be 'cone' or 'ellipsoid', got '" + s + "'");
    }
  }
  map.CheckNoUnknownKeys();
}

void ParseArm(YamlMap map, ArmDims* arm) {
  ParsePartDims(map.Map("upper_arm"), true, &arm->upper_arm, nullptr);
  ParsePartDims(map.Map("forearm"), true, &arm->forearm, nullptr);
  ParsePartDims(map.Map("hand"), true, &arm->hand, &arm->hand_shape);
  map.CheckNoUnknownKeys();
}

int DofKey(YamlMap& map, const std::string& key) {
  const auto i = DofIndex(key);
  if (!i)
    map.Fail(key, "is not a DOF name (expected one of r_shoulder_flex, ...)");
  return *i;
}

void EmitDims(const PartDims& d, bool radius1, YAML::Emitter* out) {
  *out << YAML::BeginMap;
  *out << YAML::Key << "length" << YAML::Value << d.length;
  *out << YAML::Key << "radius0" << YAML::Value << d.radius0;
  if (radius1) *out << YAML::Key << "radius1" << YAML::Value << d.radius1;
  *out << YAML::Key << "aspect" << YAML::Value << d.aspect;
}

void EmitVector(const double* v, int n, YAML::Emitter* out) {
  *out << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < n; ++i) *out << v[i];
  *out << YAML::EndSeq;
}

}  // namespace

Model ParseModel(YamlMap map) {
  Model m;
  m.shoulder_half_width =
      map.Double("shoulder_half_width", m.shoulder_half_width);
  {
    YamlMap t = map.Map("torso");
    m.torso.top = t.Double("top", m.torso.top);
    ParsePartDims(t, true, &m.torso.body, nullptr);
  }
  {
    YamlMap h = map.Map("head");
    m.head.neck = h.Double("neck", m.head.neck);
    ParsePartDims(h, false, &m.head.body, nullptr);
  }
  ArmDims both;
  ParseArm(map.Map("arms"), &both);
  m.arms = {both, both};
  ParseArm(map.Map("right_arm"), &m.arms[static_cast<int>(Side::kRight)]);
  ParseArm(map.Map("left_arm"), &m.arms[static_cast<int>(Side::kLeft)]);

  YamlMap limits = map.Map("limits");
  for (const std::string& key : limits.Keys()) {
    const int i = DofKey(limits, key);
    const auto v = limits.Doubles(key, 2);
    m.limits[i] = {v[0], v[1]};
  }
  limits.CheckNoUnknownKeys();

  YAML::Node fixed = map.Node("fixed");
  if (fixed.IsDefined()) {
    if (!fixed.IsSequence()) map.Fail("fixed", "must be a list of DOF names");
    for (const auto& item : fixed) {
      const auto i = item.IsScalar() ? DofIndex(item.Scalar()) : std::nullopt;
      if (!i)
        map.Fail("fixed",
                 "'" + (item.IsScalar() ? item.Scalar() : std::string("?")) +
                     "' is not a DOF name");
      m.fixed[*i] = true;
    }
  }
  YamlMap rest = map.Map("rest_pose");
  for (const std::string& key : rest.Keys()) {
    const int i = DofKey(rest, key);
    m.rest_pose[i] = rest.Double(key, 0.0);
  }
  rest.CheckNoUnknownKeys();
  map.CheckNoUnknownKeys();
  m.Check(map.file());
  return m;
}

Camera ParseCamera(YamlMap map) {
  Camera c;
  c.width = map.Int("width", c.width);
  c.height = map.Int("height", c.height);
  if (c.width <= 0) map.Fail("width", "must be > 0");
  if (c.height <= 0) map.Fail("height", "must be > 0");
  const bool has_k = map.Has("K");
  const bool has_f =
      map.Has("fx") || map.Has("fy") || map.Has("cx") || map.Has("cy");
  if (has_k && has_f) map.Fail("K", "give either K or fx/fy/cx/cy, not both");
  const bool has_pose = map.Has("camera_from_world");
  const bool has_look = map.Has("look_at");
  if (has_pose && has_look) {
    map.Fail("look_at", "give either camera_from_world or look_at, not both");
  }
  Camera base = Camera::Default(c.width, c.height);
  if (has_look) {
    YamlMap look = map.Map("look_at");
    const auto eye = look.Doubles("eye", 3);
    const auto target = look.Doubles("target", 3);
    const auto up =
        look.OptionalDoubles("up", 3).value_or(std::vector<double>{0, 1, 0});
    look.CheckNoUnknownKeys();
    base = Camera::LookAt(
        c.width, c.height, base.K(0, 0), {eye[0], eye[1], eye[2]},
        {target[0], target[1], target[2]}, {up[0], up[1], up[2]});
  }
  c.K = base.K;
  c.camera_from_world = base.camera_from_world;
  if (has_k) {
    YAML::Node k = map.Node("K");
    if (!k.IsSequence() || k.size() != 3)
      map.Fail("K", "must be a 3x3 list of rows");
    for (int r = 0; r < 3; ++r) {
      if (!k[r].IsSequence() || k[r].size() != 3)
        map.Fail("K", "must be a 3x3 list of rows");
      for (int col = 0; col < 3; ++col) {
        try {
          c.K(r, col) = k[r][col].as<double>();
        } catch (const YAML::Exception&) {
          map.Fail("K", "entries must be numbers");
        }
      }
    }
  } else {
    c.K(0, 0) = map.Double("fx", c.K(0, 0));
    c.K(1, 1) = map.Double("fy", c.K(0, 0));
    c.K(0, 2) = map.Double("cx", c.K(0, 2));
    c.K(1, 2) = map.Double("cy", c.K(1, 2));
  }
  if (has_pose) {
    YamlMap pose = map.Map("camera_from_world");
    const auto t = pose.Doubles("translation", 3);
    YAML::Node r = pose.Node("rotation");
    if (!r.IsSequence() || r.size() != 3)
      pose.Fail("rotation", "must be a 3x3 list of rows");
    Eigen::Matrix3d rot;
    for (int i = 0; i < 3; ++i) {
      if (!r[i].IsSequence() || r[i].size() != 3)
        pose.Fail("rotation", "must be a 3x3 list of rows");
      for (int j = 0; j < 3; ++j) {
        try {
          rot(i, j) = r[i][j].as<double>();
        } catch (const YAML::Exception&) {
          pose.Fail("rotation", "entries must be numbers");
        }
      }
    }
    pose.CheckNoUnknownKeys();
    c.camera_from_world.linear() = rot;
    c.camera_from_world.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  }
  map.CheckNoUnknownKeys();
  c.Check(map.file());
  return c;
}

Model LoadModelFile(const std::string& path) {
  return ParseModel(YamlMap(LoadYamlFile(path), path));
}

Camera LoadCameraFile(const std::string& path) {
  return ParseCamera(YamlMap(LoadYamlFile(path), path));
}

void EmitModel(const Model& m, YAML::Emitter* out) {
  out->SetDoublePrecision(17);
  *out << YAML::BeginMap;
  *out << YAML::Key << "shoulder_half_width" << YAML::Value
       << m.shoulder_half_width;
  *out << YAML::Key << "torso" << YAML::Value;
  EmitDims(m.torso.body, true, out);
  *out << YAML::Key << "top" << YAML::Value << m.torso.top << YAML::EndMap;
  *out << YAML::Key << "head" << YAML::Value;
  EmitDims(m.head.body, false, out);
  *out << YAML::Key << "neck" << YAML::Value << m.head.neck << YAML::EndMap;
  for (Side s : kSides) {
    const ArmDims& a = m.arms[static_cast<int>(s)];
    *out << YAML::Key << (s == Side::kRight ? "right_arm" : "left_arm")
         << YAML::Value << YAML::BeginMap;
    *out << YAML::Key << "upper_arm" << YAML::Value;
    EmitDims(a.upper_arm, true, out);
    *out << YAML::EndMap;
    *out << YAML::Key << "forearm" << YAML::Value;
    EmitDims(a.forearm, true, out);
    *out << YAML::EndMap;
    *out << YAML::Key << "hand" << YAML::Value;
    EmitDims(a.hand, true, out);
    *out << YAML::Key << "shape" << YAML::Value
         << (a.hand_shape == ShapeType::kCone ? "cone" : "ellipsoid")
         << YAML::EndMap;
    *out << YAML::EndMap;
  }
  *out << YAML::Key << "limits" << YAML::Value << YAML::BeginMap;
  for (int i = 0; i < kNumDofs; ++i) {
    const double v[2] = {m.limits[i].min, m.limits[i].max};
    *out << YAML::Key << std::string(kDofNames[i]) << YAML::Value;
    EmitVector(v, 2, out);
  }
  *out << YAML::EndMap;
  *out << YAML::Key << "fixed" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < kNumDofs; ++i) {
    if (m.fixed[i]) *out << std::string(kDofNames[i]);
  }
  *out << YAML::EndSeq;
  *out << YAML::Key << "rest_pose" << YAML::Value << YAML::BeginMap;
  for (int i = 0; i < kNumDofs; ++i) {
    *out << YAML::Key << std::string(kDofNames[i]) << YAML::Value
         << m.rest_pose[i];
  }
  *out << YAML::EndMap;
  *out << YAML::EndMap;
}

void EmitCamera(const Camera& c, YAML::Emitter* out) {
  out->SetDoublePrecision(17);
  *out << YAML::BeginMap;
  *out << YAML::Key << "width" << YAML::Value << c.width;
  *out << YAML::Key << "height" << YAML::Value << c.height;
  *out << YAML::Key << "K" << YAML::Value << YAML::BeginSeq;
  for (int r = 0; r < 3; ++r) {
    const double row[3] = {c.K(r, 0), c.K(r, 1), c.K(r, 2)};
    EmitVector(row, 3, out);
  }
  *out << YAML::EndSeq;
  *out << YAML::Key << "camera_from_world" << YAML::Value << YAML::BeginMap;
  *out << YAML::Key << "rotation" << YAML::Value << YAML::BeginSeq;
  for (int r = 0; r < 3; ++r) {
    const Eigen::Matrix3d rot = c.camera_from_world.linear();
    const double row[3] = {rot(r, 0), rot(r, 1), rot(r, 2)};
    EmitVector(row, 3, out);
  }
  *out << YAML::EndSeq;
  const Eigen::Vector3d t = c.camera_from_world.translation();
  *out << YAML::Key << "translation" << YAML::Value;
  EmitVector(t.data(), 3, out);
  *out << YAML::EndMap;
  *out << YAML::EndMap;
}

}  // namespace qmocap
