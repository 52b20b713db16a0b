#include "eval/thresholds.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "tracker/model/error.h"
#include "tracker/model/yaml_util.h"

namespace qmocap::eval {
namespace {

std::string KnownNames(const std::vector<MetricSpec>& specs) {
  std::string out;
  for (const MetricSpec& s : specs) {
    if (!out.empty()) out += ", ";
    out += s.name;
  }
  return out;
}

Bound ParseBound(YamlMap& parent, const std::string& key) {
  if (!parent.Node(key).IsMap()) {
    parent.Fail(key, "must be a mapping like {max: 5} or {min: 0.9}");
  }
  YamlMap map = parent.Map(key);
  Bound b;
  if (map.Has("max")) b.max = map.RequiredDouble("max");
  if (map.Has("min")) b.min = map.RequiredDouble("min");
  map.CheckNoUnknownKeys();
  if (!b.min && !b.max) parent.Fail(key, "needs max or min");
  return b;
}

std::map<std::string, Bound> ParseDofBounds(YamlMap& parent,
                                            const std::string& key) {
  YamlMap map = parent.Map(key);
  std::map<std::string, Bound> out;
  for (const std::string& metric : map.Keys()) {
    if (!IsDofMetric(metric)) {
      map.Fail(metric, "unknown per-DOF metric; known: " +
                           KnownNames(DofMetricSpecs()));
    }
    out[metric] = ParseBound(map, metric);
  }
  map.CheckNoUnknownKeys();
  return out;
}

ThresholdSet ParseSet(YamlMap& map, bool top_level, Thresholds* thresholds) {
  ThresholdSet set;
  for (const std::string& key : map.Keys()) {
    if (key == "per_dof") {
      YamlMap dofs = map.Map("per_dof");
      for (const std::string& dof : dofs.Keys()) {
        const std::optional<int> index = DofIndex(dof);
        if (!index) dofs.Fail(dof, "unknown DOF name");
        set.per_dof[*index] = ParseDofBounds(dofs, dof);
      }
      dofs.CheckNoUnknownKeys();
    } else if (key == "per_scene" && top_level) {
      YamlMap scenes = map.Map("per_scene");
      for (const std::string& scene : scenes.Keys()) {
        YamlMap scene_map = scenes.Map(scene);
        thresholds->per_scene[scene] = ParseSet(scene_map, false, thresholds);
      }
      scenes.CheckNoUnknownKeys();
    } else if (key == "settings" && top_level) {
      YamlMap s = map.Map("settings");
      ThresholdSettings& t = thresholds->settings;
      if (s.Has("pck_3d_mm")) t.pck_3d_mm = s.RequiredDouble("pck_3d_mm");
      if (s.Has("pck_2d_px")) t.pck_2d_px = s.RequiredDouble("pck_2d_px");
      if (s.Has("lost_wrist_mm")) {
        t.lost_wrist_mm = s.RequiredDouble("lost_wrist_mm");
      }
      s.CheckNoUnknownKeys();
    } else if (IsGlobalMetric(key)) {
      set.global[key] = ParseBound(map, key);
    } else {
      map.Fail(
          key,
          "unknown metric; known: " + KnownNames(GlobalMetricSpecs()) +
              (top_level ? ", per_dof, per_scene, settings" : ", per_dof"));
    }
  }
  map.CheckNoUnknownKeys();
  return set;
}

void Refine(std::map<std::string, Bound>* base,
            const std::map<std::string, Bound>& over) {
  for (const auto& [metric, bound] : over) {
    Bound& b = (*base)[metric];
    if (bound.min) b.min = bound.min;
    if (bound.max) b.max = bound.max;
  }
}

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace

std::string FormatValue(double value) {
  if (std::isnan(value)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.4g", value);
  if (std::abs(value) >= 1e4) std::snprintf(buf, sizeof(buf), "%.0f", value);
  return buf;
}

ThresholdSet Thresholds::ForScene(const std::string& scene) const {
  ThresholdSet out = base;
  const auto it = per_scene.find(scene);
  if (it == per_scene.end()) return out;
  Refine(&out.global, it->second.global);
  for (const auto& [dof, bounds] : it->second.per_dof) {
    Refine(&out.per_dof[dof], bounds);
  }
  return out;
}

void Thresholds::ApplySettings(EvalOptions* options) const {
  if (settings.pck_3d_mm) options->pck_3d_mm = *settings.pck_3d_mm;
  if (settings.pck_2d_px) options->pck_2d_px = *settings.pck_2d_px;
  if (settings.lost_wrist_mm) options->lost_wrist_mm = *settings.lost_wrist_mm;
}

namespace {

Thresholds FromRoot(const YAML::Node& root, const std::string& file) {
  Thresholds t;
  t.file = file;
  if (root.IsNull()) return t;  // an empty file bounds nothing
  if (!root.IsMap()) throw InputError(file, "", "must be a YAML mapping");
  YamlMap map(root, file);
  t.base = ParseSet(map, true, &t);
  EvalOptions check;
  t.ApplySettings(&check);
  try {
    check.Check();
  } catch (const InputError& e) {
    throw InputError(file, "settings." + e.field(), "must be > 0");
  }
  return t;
}

}  // namespace

Thresholds ParseThresholds(const std::string& yaml_text,
                           const std::string& file_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(file_name, "", std::string("bad YAML: ") + e.what());
  }
  return FromRoot(root, file_name);
}

Thresholds LoadThresholds(const std::string& path) {
  return FromRoot(LoadYamlFile(path), path);
}

std::string ThresholdCheck::Name() const {
  return dof.empty() ? metric : dof + "." + metric;
}

std::string ThresholdCheck::Describe() const {
  std::string s = Name() + " = " + FormatValue(value);
  if (passed) {
    s += is_max ? " <= max " : " >= min ";
  } else if (std::isnan(value)) {
    s += is_max ? ", needs max " : ", needs min ";
  } else {
    s += is_max ? " > max " : " < min ";
  }
  s += FormatValue(limit);
  if (!scene.empty()) s += " (scene " + scene + ")";
  return s;
}

std::vector<ThresholdCheck> CheckThresholds(const Metrics& metrics,
                                            const ThresholdSet& set,
                                            const std::string& scene) {
  std::vector<ThresholdCheck> out;
  auto add = [&](const std::string& dof, const std::string& metric,
                 const Bound& bound, double value) {
    for (int k = 0; k < 2; ++k) {
      const std::optional<double>& limit = k == 0 ? bound.max : bound.min;
      if (!limit) continue;
      ThresholdCheck c;
      c.scene = scene;
      c.dof = dof;
      c.metric = metric;
      c.is_max = k == 0;
      c.limit = *limit;
      c.value = value;
      c.passed = !std::isnan(value) &&
                 (c.is_max ? value <= c.limit : value >= c.limit);
      out.push_back(c);
    }
  };
  for (const MetricSpec& spec : GlobalMetricSpecs()) {
    const auto it = set.global.find(std::string(spec.name));
    if (it != set.global.end()) {
      add("", it->first, it->second, GlobalMetric(metrics, spec.name));
    }
  }
  for (const auto& [dof, bounds] : set.per_dof) {
    for (const MetricSpec& spec : DofMetricSpecs()) {
      const auto it = bounds.find(std::string(spec.name));
      if (it != bounds.end()) {
        add(std::string(kDofNames[dof]), it->first, it->second,
            DofMetric(metrics, dof, spec.name));
      }
    }
  }
  return out;
}

bool AllPassed(const std::vector<ThresholdCheck>& checks) {
  for (const ThresholdCheck& c : checks) {
    if (!c.passed) return false;
  }
  return true;
}

std::string JUnitXml(const std::vector<ThresholdCheck>& checks,
                     const std::string& suite_name) {
  // Group by scene, keeping first-seen order.
  std::vector<std::string> scenes;
  for (const ThresholdCheck& c : checks) {
    bool seen = false;
    for (const std::string& s : scenes) seen = seen || s == c.scene;
    if (!seen) scenes.push_back(c.scene);
  }
  int failures = 0;
  for (const ThresholdCheck& c : checks) failures += c.passed ? 0 : 1;
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  xml << "<testsuites name=\"" << XmlEscape(suite_name) << "\" tests=\""
      << checks.size() << "\" failures=\"" << failures << "\">\n";
  for (const std::string& scene : scenes) {
    int n = 0, f = 0;
    for (const ThresholdCheck& c : checks) {
      if (c.scene != scene) continue;
      ++n;
      f += c.passed ? 0 : 1;
    }
    const std::string name = scene.empty() ? suite_name : scene;
    xml << "  <testsuite name=\"" << XmlEscape(name) << "\" tests=\"" << n
        << "\" failures=\"" << f << "\" errors=\"0\">\n";
    for (const ThresholdCheck& c : checks) {
      if (c.scene != scene) continue;
      const std::string test =
          c.Name() + (c.is_max ? " <= " : " >= ") + FormatValue(c.limit);
      xml << "    <testcase classname=\"qmocap.eval." << XmlEscape(name)
          << "\" name=\"" << XmlEscape(test) << "\">";
      if (c.passed) {
        xml << "<system-out>" << XmlEscape(c.Describe()) << "</system-out>";
      } else {
        xml << "<failure message=\"" << XmlEscape(c.Describe())
            << "\" type=\"threshold\"/>";
      }
      xml << "</testcase>\n";
    }
    xml << "  </testsuite>\n";
  }
  xml << "</testsuites>\n";
  return xml.str();
}

}  // namespace qmocap::eval
