# Accuracy gate of the quick suite (docs/metrics.md, docs/bench.md), named by
# quick.yaml and read by `qmocap-bench scenes/suite --quick` in `make test`
# (every scene, first 60 frames, 640x480, tracker defaults, 500 particles,
# seed 1). The full suite has its own file, thresholds.yaml.
#
# Every bound comes from measured results of the tracker it guards, never
# raised to make a failing run pass. Measured 2026-12-25 with seeds 1, 2 and 3
# (the seed spread shows how far a change that only reshuffles random numbers
# moves each figure), last after the shoulder-extension prior was made to
# fade out towards an arm raised sideways. Each bound is the smaller (for
# PCK3D the larger) of its earlier value and the margin rule below applied to
# these figures, so no bound rose:
#
#   scene                   MAE deg (s1/s2/s3)    MPJPE mm (s1/s2/s3)   PCK3D (min)  lost (max)
#   arms_crossing           7.50/ 7.75/ 7.02       70.8/  76.7/  67.9     0.383        0.167
#   distractor              2.15/ 2.19/ 2.46       18.7/  17.0/  21.8     0.897        0.000
#   fast_blur              15.18/19.35/17.83      181.4/ 210.8/ 203.4     0.306        0.883
#   low_light_noise         1.85/ 1.75/ 1.62       15.3/  15.2/  13.0     0.978        0.000
#   mocap_cmu_131          12.97/15.06/14.26      165.6/ 188.9/ 175.9     0.072        0.900
#   one_arm_clutter         1.84/ 1.72/ 1.85       14.0/  12.4/  15.5     0.972        0.000
#   one_arm_plain           1.45/ 1.27/ 1.41       11.8/  11.9/  12.3     0.994        0.000
#   reach_out_of_plane      3.92/ 4.60/ 5.24       24.5/  28.2/  29.3     0.778        0.000
#   two_arms_clutter        4.80/ 4.56/ 4.78       66.8/  64.4/  68.3     0.628        0.250
#   two_arms_mild_clutter   2.06/ 1.99/ 1.91       19.5/  17.6/  17.1     0.925        0.000
#
# Margin: MAE and MPJPE at most 1.25 x the worst of the three seeds; PCK3D at
# least the worst seed - 0.10; lost fraction at most the worst seed + 0.10
# (no bound where that reaches 1). Scenes the tracker does not handle yet
# (fast_blur, mocap_cmu_131) are gated too, so they cannot get worse unseen.
# Structural bounds: no frame missing or skipped.
missing_frames: {max: 0}
skipped_frames: {max: 0}

per_scene:
  arms_crossing:
    {mae_deg: {max: 9.7}, mpjpe_mm: {max: 93}, pck3d: {min: 0.29}, lost_fraction: {max: 0.20}}
  distractor:
    {mae_deg: {max: 3.1}, mpjpe_mm: {max: 28}, pck3d: {min: 0.79}, lost_fraction: {max: 0.10}}
  fast_blur:
    {mae_deg: {max: 20.1}, mpjpe_mm: {max: 236}, pck3d: {min: 0.20}, lost_fraction: {max: 0.94}}
  low_light_noise:
    {mae_deg: {max: 2.4}, mpjpe_mm: {max: 20}, pck3d: {min: 0.87}, lost_fraction: {max: 0.10}}
  mocap_cmu_131:
    {mae_deg: {max: 18.9}, mpjpe_mm: {max: 237}, lost_fraction: {max: 0.99}}
  one_arm_clutter:
    {mae_deg: {max: 2.4}, mpjpe_mm: {max: 20}, pck3d: {min: 0.87}, lost_fraction: {max: 0.10}}
  one_arm_plain:
    {mae_deg: {max: 1.8}, mpjpe_mm: {max: 16}, pck3d: {min: 0.90}, lost_fraction: {max: 0.10}}
  reach_out_of_plane:
    {mae_deg: {max: 6.4}, mpjpe_mm: {max: 37}, pck3d: {min: 0.67}, lost_fraction: {max: 0.10}}
  two_arms_clutter:
    {mae_deg: {max: 6.0}, mpjpe_mm: {max: 86}, pck3d: {min: 0.52}, lost_fraction: {max: 0.35}}
  two_arms_mild_clutter:
    {mae_deg: {max: 2.6}, mpjpe_mm: {max: 25}, pck3d: {min: 0.82}, lost_fraction: {max: 0.10}}
