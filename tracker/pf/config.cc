#include "tracker/pf/config.h"

#include <cmath>
#include <numbers>

#include "tracker/model/error.h"
#include "tracker/model/yaml_util.h"

namespace qmocap::pf {
namespace {

const char* TargetName(StabilisationOptions::Target target) {
  switch (target) {
    case StabilisationOptions::Target::kLast:
      return "last";
    case StabilisationOptions::Target::kInitial:
      return "initial";
    case StabilisationOptions::Target::kRest:
      break;
  }
  return "rest";
}

constexpr double kDeg = std::numbers::pi / 180.0;

// Per-DOF process noise, degrees: shoulders rotate less per frame than the
// elbow bends, and the axial rotation is the least observable.
constexpr std::array<double, kDofsPerArm> kNoiseDeg = {2.4, 2.4, 2.4, 3.2};

const char* MotionName(MotionMode m) {
  switch (m) {
    case MotionMode::kNone:
      return "none";
    case MotionMode::kNormalFlow:
      return "normal_flow";
    case MotionMode::kDifference:
      return "difference";
    case MotionMode::kFarneback:
      return "farneback";
  }
  return "none";
}

using DofValues = std::array<double, kNumDofs>;

// A per-DOF map (`default` and DOF names) under `key` of `parent`, over
// `values`; file values times `unit`.
void ReadDofMap(YamlMap& parent, const std::string& key, double unit,
                DofValues* values) {
  YamlMap m = parent.Map(key);
  if (m.Has("default")) values->fill(m.Double("default", 0.0) * unit);
  for (int d = 0; d < kNumDofs; ++d) {
    const std::string name(kDofNames[d]);
    if (m.Has(name)) (*values)[d] = m.Double(name, 0.0) * unit;
  }
  m.CheckNoUnknownKeys();
}

// The inverse of ReadDofMap: every DOF by name, in file units.
nlohmann::json DofMapJson(const DofValues& values, double unit) {
  nlohmann::json j = nlohmann::json::object();
  for (int d = 0; d < kNumDofs; ++d) {
    j[std::string(kDofNames[d])] = values[d] / unit;
  }
  return j;
}

// A key that is `auto` (stored as 0) or a factor in (0, max].
void ReadAutoOrFactor(YamlMap& m, const std::string& key, double max,
                      const std::string& range, double* value) {
  if (!m.Has(key)) return;
  if (m.String(key, "") == "auto") {
    *value = 0.0;
    return;
  }
  *value = m.Double(key, *value);
  if (!(*value > 0.0 && *value <= max)) {
    m.Fail(key, "must be 'auto' or a number in " + range + ", got " +
                    std::to_string(*value));
  }
}

}  // namespace

TrackerConfig TrackerConfig::Defaults() {
  TrackerConfig c;
  for (int d = 0; d < kNumDofs; ++d) {
    c.filter.process_noise[d] = kNoiseDeg[d % kDofsPerArm] * kDeg;
  }
  // The local search after each weighting (docs/tracker.md, "Local
  // search"); the filter's own default is off.
  c.filter.search_rounds = 3;
  return c;
}

void TrackerConfig::Check(const std::string& source) const {
  filter.Check(source);
  features.Check(source);
  likelihood.Check(source);
  proposals.Check(source);
}

TrackerConfig LoadTrackerConfig(const std::string& path) {
  TrackerConfig c = TrackerConfig::Defaults();
  YamlMap root(LoadYamlFile(path), path);
  c.filter.particles = root.Int("particles", c.filter.particles);
  c.filter.seed = root.Uint64("seed", c.filter.seed);
  {
    YamlMap m = root.Map("filter");
    const std::string resample = m.String("resample", "always");
    if (resample == "always") {
      c.filter.resample = ResampleMode::kAlways;
    } else if (resample == "ess") {
      c.filter.resample = ResampleMode::kEss;
    } else {
      m.Fail("resample", "must be 'always' or 'ess', got '" + resample + "'");
    }
    c.filter.ess_threshold = m.Double("ess_threshold", c.filter.ess_threshold);
    const std::string estimate = m.String("estimate", "mean");
    if (estimate == "mean") {
      c.filter.estimate = EstimateMode::kMean;
    } else if (estimate == "map") {
      c.filter.estimate = EstimateMode::kMap;
    } else {
      m.Fail("estimate", "must be 'mean' or 'map', got '" + estimate + "'");
    }
    c.filter.ar_damping = m.Double("ar_damping", c.filter.ar_damping);
    ReadDofMap(m, "process_noise_deg", kDeg, &c.filter.process_noise);
    c.filter.estimate_fraction =
        m.Double("estimate_fraction", c.filter.estimate_fraction);
    c.filter.estimate_noise_scale =
        m.Double("estimate_noise_scale", c.filter.estimate_noise_scale);
    c.filter.wide_fraction = m.Double("wide_fraction", c.filter.wide_fraction);
    c.filter.wide_noise_scale =
        m.Double("wide_noise_scale", c.filter.wide_noise_scale);
    c.filter.flip_fraction = m.Double("flip_fraction", c.filter.flip_fraction);
    c.filter.flip_prior = m.Double("flip_prior", c.filter.flip_prior);
    c.filter.layers = m.Int("layers", c.filter.layers);
    c.filter.anneal_rate = m.Double("anneal_rate", c.filter.anneal_rate);
    c.filter.anneal_noise = m.Double("anneal_noise", c.filter.anneal_noise);
    c.filter.partitioned = m.Bool("partitioned", c.filter.partitioned);
    c.filter.smoothing_lag = m.Int("smoothing_lag", c.filter.smoothing_lag);
    {
      YamlMap search = m.Map("search");
      c.filter.search_rounds = search.Int("rounds", c.filter.search_rounds);
      c.filter.search_candidates =
          search.Int("candidates", c.filter.search_candidates);
      c.filter.search_scale = search.Double("scale", c.filter.search_scale);
      c.filter.search_min_gain =
          search.Double("min_gain", c.filter.search_min_gain);
      c.filter.search_share = search.Double("share", c.filter.search_share);
      {
        YamlMap hp = search.Map("hand_proposals");
        HandProposalOptions& o = c.proposals;
        o.enabled = hp.Bool("enabled", o.enabled);
        o.peaks = hp.Int("peaks", o.peaks);
        o.ratio_cap = hp.Double("ratio_cap", o.ratio_cap);
        o.min_score = hp.Double("min_score", o.min_score);
        o.step_px = hp.Int("step_px", o.step_px);
        o.swivel_rad = hp.Double("swivel_rad", o.swivel_rad);
        o.skip_hand_fraction =
            hp.Double("skip_hand_fraction", o.skip_hand_fraction);
        hp.CheckNoUnknownKeys();
      }
      search.CheckNoUnknownKeys();
    }
    m.CheckNoUnknownKeys();
  }
  {
    YamlMap m = root.Map("features");
    FeatureOptions& f = c.features;
    f.blur_sigma_px = m.Double("blur_sigma_px", f.blur_sigma_px);
    f.canny_low = m.Double("canny_low", f.canny_low);
    f.canny_high = m.Double("canny_high", f.canny_high);
    f.moving_canny_scale = m.Double("moving_canny_scale", f.moving_canny_scale);
    f.colour_edges = m.Bool("colour_edges", f.colour_edges);
    f.motion_blur_px = m.Int("motion_blur_px", f.motion_blur_px);
    f.motion_noise_factor =
        m.Double("motion_noise_factor", f.motion_noise_factor);
    f.dt_truncate_px =
        static_cast<float>(m.Double("dt_truncate_px", f.dt_truncate_px));
    f.dt_mask = m.Int("dt_mask", f.dt_mask);
    const std::string motion = m.String("motion", MotionName(f.motion));
    if (motion == "none") {
      f.motion = MotionMode::kNone;
    } else if (motion == "normal_flow") {
      f.motion = MotionMode::kNormalFlow;
    } else if (motion == "difference") {
      f.motion = MotionMode::kDifference;
    } else if (motion == "farneback") {
      f.motion = MotionMode::kFarneback;
    } else {
      m.Fail("motion",
             "must be none, normal_flow, difference or farneback, got '" +
                 motion + "'");
    }
    f.normal_flow_px = m.Double("normal_flow_px", f.normal_flow_px);
    f.motion_min_diff = m.Double("motion_min_diff", f.motion_min_diff);
    f.min_gradient = m.Double("min_gradient", f.min_gradient);
    f.motion_dilate_px = m.Int("motion_dilate_px", f.motion_dilate_px);
    ReadAutoOrFactor(m, "scale", kMaxProcessingScale, "(0, 2]", &f.scale);
    f.reference_px_per_m = m.Double("reference_px_per_m", f.reference_px_per_m);
    ReadAutoOrFactor(m, "gain", kMaxGain, "(0, 8]", &f.gain);
    f.auto_gain_below = m.Double("auto_gain_below", f.auto_gain_below);
    f.auto_gain_level = m.Double("auto_gain_level", f.auto_gain_level);
    m.CheckNoUnknownKeys();
  }
  {
    YamlMap m = root.Map("edges");
    EdgeCostOptions& e = c.likelihood.edges;
    e.sample_step_px = m.Double("sample_step_px", e.sample_step_px);
    e.k_ch = m.Double("k_ch", e.k_ch);
    c.features.k_of = m.Double("k_of", c.features.k_of);
    e.hidden_cost_px = m.Double("hidden_cost_px", e.hidden_cost_px);
    e.static_parts = m.Bool("static_parts", e.static_parts);
    e.orientation_tolerance_deg =
        m.Double("orientation_tolerance_deg", e.orientation_tolerance_deg);
    e.orientation_mismatch_px =
        m.Double("orientation_mismatch_px", e.orientation_mismatch_px);
    m.CheckNoUnknownKeys();
  }
  {
    YamlMap m = root.Map("colour");
    LikelihoodOptions& l = c.likelihood;
    l.use_colour = m.Bool("enabled", l.use_colour);
    c.features.colour_bins = m.Int("bins", c.features.colour_bins);
    c.features.colour_soft = m.Bool("soft_bins", c.features.colour_soft);
    l.colour.k_bh = m.Double("k_bh", l.colour.k_bh);
    l.lambda1 = m.Double("lambda1", l.lambda1);
    l.colour.grid_along = m.Int("grid_along", l.colour.grid_along);
    l.colour.grid_across = m.Int("grid_across", l.colour.grid_across);
    l.colour.width_fraction =
        m.Double("width_fraction", l.colour.width_fraction);
    m.CheckNoUnknownKeys();
  }
  {
    YamlMap m = root.Map("prior");
    LikelihoodOptions& l = c.likelihood;
    l.prior.k_s = m.Double("k_s", l.prior.k_s);
    ReadDofMap(m, "dof_weight", 1.0, &l.prior.dof_weight);
    l.lambda2 = m.Double("lambda2", l.lambda2);
    l.prior.extension_k = m.Double("extension_k", l.prior.extension_k);
    l.prior.extension_from_init =
        m.Bool("extension_from_init", l.prior.extension_from_init);
    const std::string target = m.String("target", TargetName(l.prior.target));
    using Target = StabilisationOptions::Target;
    if (target == "rest") {
      l.prior.target = Target::kRest;
    } else if (target == "last") {
      l.prior.target = Target::kLast;
    } else if (target == "initial") {
      l.prior.target = Target::kInitial;
    } else {
      m.Fail("target",
             "must be 'rest', 'last' or 'initial', got '" + target + "'");
    }
    m.CheckNoUnknownKeys();
  }
  {
    YamlMap m = root.Map("collision");
    LikelihoodOptions& l = c.likelihood;
    l.lambda3 = m.Double("lambda3", l.lambda3);
    l.collision.margin_m = m.Double("margin_m", l.collision.margin_m);
    l.collision.torso_samples = m.Int("samples", l.collision.torso_samples);
    m.CheckNoUnknownKeys();
  }
  {
    YamlMap m = root.Map("projection");
    ProjectionOptions& p = c.likelihood.projection;
    p.ellipse_segments = m.Int("ellipse_segments", p.ellipse_segments);
    p.cap_arcs = m.Bool("cap_arcs", p.cap_arcs);
    m.CheckNoUnknownKeys();
  }
  root.CheckNoUnknownKeys();
  c.features.orientation = c.likelihood.edges.orientation_tolerance_deg > 0.0;
  c.Check(path);
  return c;
}

nlohmann::json ConfigToJson(const TrackerConfig& c) {
  using nlohmann::json;
  const FeatureOptions& f = c.features;
  const LikelihoodOptions& l = c.likelihood;
  return json{
      {"particles", c.filter.particles},
      {"seed", c.filter.seed},
      {"filter",
       {{"resample",
         c.filter.resample == ResampleMode::kAlways ? "always" : "ess"},
        {"ess_threshold", c.filter.ess_threshold},
        {"estimate", c.filter.estimate == EstimateMode::kMean ? "mean" : "map"},
        {"ar_damping", c.filter.ar_damping},
        {"process_noise_deg", DofMapJson(c.filter.process_noise, kDeg)},
        {"estimate_fraction", c.filter.estimate_fraction},
        {"estimate_noise_scale", c.filter.estimate_noise_scale},
        {"wide_fraction", c.filter.wide_fraction},
        {"wide_noise_scale", c.filter.wide_noise_scale},
        {"flip_fraction", c.filter.flip_fraction},
        {"flip_prior", c.filter.flip_prior},
        {"layers", c.filter.layers},
        {"anneal_rate", c.filter.anneal_rate},
        {"anneal_noise", c.filter.anneal_noise},
        {"partitioned", c.filter.partitioned},
        {"smoothing_lag", c.filter.smoothing_lag},
        {"search",
         {{"rounds", c.filter.search_rounds},
          {"candidates", c.filter.search_candidates},
          {"scale", c.filter.search_scale},
          {"min_gain", c.filter.search_min_gain},
          {"share", c.filter.search_share},
          {"hand_proposals",
           {{"enabled", c.proposals.enabled},
            {"peaks", c.proposals.peaks},
            {"ratio_cap", c.proposals.ratio_cap},
            {"min_score", c.proposals.min_score},
            {"step_px", c.proposals.step_px},
            {"swivel_rad", c.proposals.swivel_rad},
            {"skip_hand_fraction", c.proposals.skip_hand_fraction}}}}}}},
      {"features",
       {{"blur_sigma_px", f.blur_sigma_px},
        {"canny_low", f.canny_low},
        {"canny_high", f.canny_high},
        {"moving_canny_scale", f.moving_canny_scale},
        {"colour_edges", f.colour_edges},
        {"motion_blur_px", f.motion_blur_px},
        {"motion_noise_factor", f.motion_noise_factor},
        {"dt_truncate_px", f.dt_truncate_px},
        {"dt_mask", f.dt_mask},
        {"motion", MotionName(f.motion)},
        {"normal_flow_px", f.normal_flow_px},
        {"motion_min_diff", f.motion_min_diff},
        {"min_gradient", f.min_gradient},
        {"motion_dilate_px", f.motion_dilate_px},
        {"scale",
         f.scale == 0.0 ? nlohmann::json("auto") : nlohmann::json(f.scale)},
        {"reference_px_per_m", f.reference_px_per_m},
        {"gain",
         f.gain == 0.0 ? nlohmann::json("auto") : nlohmann::json(f.gain)},
        {"auto_gain_below", f.auto_gain_below},
        {"auto_gain_level", f.auto_gain_level}}},
      {"edges",
       {{"sample_step_px", l.edges.sample_step_px},
        {"k_ch", l.edges.k_ch},
        {"k_of", f.k_of},
        {"hidden_cost_px", l.edges.hidden_cost_px},
        {"static_parts", l.edges.static_parts},
        {"orientation_tolerance_deg", l.edges.orientation_tolerance_deg},
        {"orientation_mismatch_px", l.edges.orientation_mismatch_px}}},
      {"colour",
       {{"enabled", l.use_colour},
        {"bins", f.colour_bins},
        {"soft_bins", f.colour_soft},
        {"k_bh", l.colour.k_bh},
        {"lambda1", l.lambda1},
        {"grid_along", l.colour.grid_along},
        {"grid_across", l.colour.grid_across},
        {"width_fraction", l.colour.width_fraction}}},
      {"prior",
       {{"k_s", l.prior.k_s},
        {"dof_weight", DofMapJson(l.prior.dof_weight, 1.0)},
        {"lambda2", l.lambda2},
        {"extension_k", l.prior.extension_k},
        {"extension_from_init", l.prior.extension_from_init},
        {"target", TargetName(l.prior.target)}}},
      {"collision",
       {{"lambda3", l.lambda3},
        {"margin_m", l.collision.margin_m},
        {"samples", l.collision.torso_samples}}},
      {"projection",
       {{"ellipse_segments", l.projection.ellipse_segments},
        {"cap_arcs", l.projection.cap_arcs}}},
  };
}

}  // namespace qmocap::pf
