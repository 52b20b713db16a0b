# Accuracy gate of the quick suite (docs/metrics.md, docs/bench.md), named by
# quick.yaml and read by `qmocap-bench scenes/suite --quick` in `make test`
# (every scene, first 60 frames, 640x480, tracker defaults, 500 particles,
# seed 1). The full suite has its own file, thresholds.yaml.
#
# Every bound comes from measured results of the tracker it guards, never
# raised to make a failing run pass. Measured 2026-12-15 with seeds 1, 2 and 3
# (the seed spread shows how far a change that only reshuffles random numbers
# moves each figure); arms_crossing re-measured the same way after its motion
# was changed to one whose forearms do not interpenetrate:
#
#   scene                   MAE deg (s1/s2/s3)    MPJPE mm (s1/s2/s3)   PCK3D (min)  lost (max)
#   arms_crossing           7.68/ 7.72/ 7.83       70.5/  74.2/  72.9     0.392        0.100
#   distractor              2.95/ 2.52/ 2.00       25.2/  24.7/  19.0     0.872        0.000
#   fast_blur              16.02/15.84/14.72      188.5/ 170.9/ 164.4     0.303        0.833
#   low_light_noise         2.42/ 1.85/ 1.71       21.1/  16.0/  15.0     0.911        0.000
#   mocap_cmu_131          14.66/16.00/14.33      176.3/ 194.3/ 171.5     0.064        0.883
#   one_arm_clutter         2.11/ 1.76/ 1.63       18.7/  16.4/  14.2     0.917        0.000
#   one_arm_plain           1.67/ 1.37/ 1.51       19.4/  14.5/  16.5     0.967        0.000
#   reach_out_of_plane      4.13/ 4.45/ 5.05       26.7/  26.8/  29.6     0.767        0.000
#   two_arms_clutter        6.52/ 4.64/ 5.58       93.9/  64.7/  76.9     0.553        0.367
#   two_arms_mild_clutter   2.29/ 2.06/ 2.37       21.0/  19.4/  22.4     0.914        0.000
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
    {mae_deg: {max: 9.8}, mpjpe_mm: {max: 93}, pck3d: {min: 0.29}, lost_fraction: {max: 0.20}}
  distractor:
    {mae_deg: {max: 3.7}, mpjpe_mm: {max: 32}, pck3d: {min: 0.77}, lost_fraction: {max: 0.10}}
  fast_blur:
    {mae_deg: {max: 20.1}, mpjpe_mm: {max: 236}, pck3d: {min: 0.20}, lost_fraction: {max: 0.94}}
  low_light_noise:
    {mae_deg: {max: 3.1}, mpjpe_mm: {max: 27}, pck3d: {min: 0.81}, lost_fraction: {max: 0.10}}
  mocap_cmu_131:
    {mae_deg: {max: 20.1}, mpjpe_mm: {max: 243}, lost_fraction: {max: 0.99}}
  one_arm_clutter:
    {mae_deg: {max: 2.7}, mpjpe_mm: {max: 24}, pck3d: {min: 0.81}, lost_fraction: {max: 0.10}}
  one_arm_plain:
    {mae_deg: {max: 2.1}, mpjpe_mm: {max: 25}, pck3d: {min: 0.86}, lost_fraction: {max: 0.10}}
  reach_out_of_plane:
    {mae_deg: {max: 6.4}, mpjpe_mm: {max: 38}, pck3d: {min: 0.66}, lost_fraction: {max: 0.10}}
  two_arms_clutter:
    {mae_deg: {max: 8.2}, mpjpe_mm: {max: 118}, pck3d: {min: 0.45}, lost_fraction: {max: 0.47}}
  two_arms_mild_clutter:
    {mae_deg: {max: 3.0}, mpjpe_mm: {max: 28}, pck3d: {min: 0.81}, lost_fraction: {max: 0.10}}
