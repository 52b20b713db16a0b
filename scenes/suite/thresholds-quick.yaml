# Accuracy gate of the quick suite (docs/metrics.md, docs/bench.md), named by
# quick.yaml and read by `qmocap-bench scenes/suite --quick` in `make test`
# (every scene, first 60 frames, 640x480, tracker defaults, 500 particles,
# seed 1). The full suite has its own file, thresholds.yaml.
#
# Every bound comes from measured results of the tracker it guards, never
# raised to make a failing run pass. Measured 2026-12-25 with seeds 1, 2 and 3
# (the seed spread shows how far a change that only reshuffles random numbers
# moves each figure), last after fixed-lag smoothing of the estimate
# (filter.smoothing_lag 4) became the default; mocap_cmu_131 again after
# prior.extension_from_init (it is the only suite scene whose initial pose
# holds an arm behind the body; the others give the same output bit for
# bit). Each bound is the smaller (for PCK3D the larger) of its earlier
# value and the margin rule below applied to these figures, so no bound rose:
#
#   scene                   MAE deg (s1/s2/s3)    MPJPE mm (s1/s2/s3)   PCK3D (min)  lost (max)
#   arms_crossing           7.17/ 7.24/ 6.43       62.6/  67.7/  58.2     0.450        0.083
#   distractor              1.89/ 1.91/ 1.97       15.0/  14.0/  16.0     0.950        0.000
#   fast_blur              15.76/19.82/18.60      189.3/ 218.7/ 217.9     0.311        0.883
#   low_light_noise         1.61/ 1.70/ 1.59       13.0/  14.5/  12.9     0.992        0.000
#   mocap_cmu_131          14.73/14.60/14.63      194.7/ 186.4/ 184.0     0.075        0.933
#   one_arm_clutter         1.79/ 1.45/ 1.73       12.5/  11.6/  15.4     0.989        0.000
#   one_arm_plain           1.22/ 1.14/ 1.12       10.8/  13.0/   9.3     0.994        0.000
#   reach_out_of_plane      2.66/ 3.11/ 3.83       16.5/  20.7/  20.6     0.861        0.000
#   two_arms_clutter        3.86/ 3.57/ 4.14       50.2/  49.4/  54.3     0.706        0.233
#   two_arms_mild_clutter   1.94/ 1.80/ 1.92       16.1/  15.8/  16.2     0.981        0.000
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
    {mae_deg: {max: 9.1}, mpjpe_mm: {max: 85}, pck3d: {min: 0.35}, lost_fraction: {max: 0.19}}
  distractor:
    {mae_deg: {max: 2.5}, mpjpe_mm: {max: 20}, pck3d: {min: 0.85}, lost_fraction: {max: 0.10}}
  fast_blur:
    {mae_deg: {max: 20.1}, mpjpe_mm: {max: 236}, pck3d: {min: 0.21}, lost_fraction: {max: 0.94}}
  low_light_noise:
    {mae_deg: {max: 2.2}, mpjpe_mm: {max: 19}, pck3d: {min: 0.89}, lost_fraction: {max: 0.10}}
  mocap_cmu_131:
    {mae_deg: {max: 18.4}, mpjpe_mm: {max: 237}, lost_fraction: {max: 0.99}}
  one_arm_clutter:
    {mae_deg: {max: 2.3}, mpjpe_mm: {max: 20}, pck3d: {min: 0.88}, lost_fraction: {max: 0.10}}
  one_arm_plain:
    {mae_deg: {max: 1.6}, mpjpe_mm: {max: 16}, pck3d: {min: 0.90}, lost_fraction: {max: 0.10}}
  reach_out_of_plane:
    {mae_deg: {max: 4.8}, mpjpe_mm: {max: 26}, pck3d: {min: 0.76}, lost_fraction: {max: 0.10}}
  two_arms_clutter:
    {mae_deg: {max: 5.2}, mpjpe_mm: {max: 68}, pck3d: {min: 0.60}, lost_fraction: {max: 0.34}}
  two_arms_mild_clutter:
    {mae_deg: {max: 2.5}, mpjpe_mm: {max: 21}, pck3d: {min: 0.88}, lost_fraction: {max: 0.10}}
