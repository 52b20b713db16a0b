# Accuracy gate of the full benchmark suite (docs/metrics.md, docs/bench.md),
# read by `qmocap-bench scenes/suite` (every scene at full length, 640x480,
# tracker defaults, 500 particles, 2 threads; seed 1 unless --seed).
# The quick CI gate has its own file, thresholds-quick.yaml.
#
# Every bound comes from measured results of the tracker it guards, never
# raised to make a failing run pass. Measured 2026-12-15 with seeds 1, 2 and 3
# (the seed spread shows how far a change that only reshuffles random numbers
# moves each figure); arms_crossing re-measured the same way after its motion
# was changed to one whose forearms do not interpenetrate:
#
#   scene                   MAE deg (s1/s2/s3)    MPJPE mm (s1/s2/s3)   PCK3D (min)  lost (max)
#   arms_crossing           7.09/ 6.80/ 7.27       62.2/  60.8/  62.4     0.456        0.044
#   distractor              4.12/ 3.33/ 8.73       37.1/  30.4/  88.4     0.708        0.456
#   fast_blur              19.49/20.04/18.21      222.8/ 224.7/ 209.9     0.292        0.933
#   low_light_noise         3.39/ 2.95/ 2.83       23.1/  20.8/  18.8     0.906        0.000
#   mocap_cmu_131          14.72/14.98/14.38      181.3/ 185.8/ 177.9     0.089        0.893
#   one_arm_clutter         1.84/ 1.88/ 1.63       16.1/  17.0/  14.5     0.960        0.000
#   one_arm_plain           1.72/ 1.89/ 1.88       16.8/  18.7/  17.6     0.931        0.000
#   reach_out_of_plane      3.15/ 3.25/ 3.65       19.8/  19.8/  21.3     0.867        0.000
#   two_arms_clutter       21.40/11.61/20.03      191.8/  91.5/ 177.4     0.358        0.716
#   two_arms_mild_clutter   2.90/ 2.93/ 3.50       28.5/  27.1/  35.3     0.822        0.067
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
    {mae_deg: {max: 9.1}, mpjpe_mm: {max: 78}, pck3d: {min: 0.35}, lost_fraction: {max: 0.15}}
  distractor:
    {mae_deg: {max: 11.0}, mpjpe_mm: {max: 111}, pck3d: {min: 0.60}, lost_fraction: {max: 0.56}}
  fast_blur:
    {mae_deg: {max: 25.1}, mpjpe_mm: {max: 281}, pck3d: {min: 0.19}}
  low_light_noise:
    {mae_deg: {max: 4.3}, mpjpe_mm: {max: 29}, pck3d: {min: 0.80}, lost_fraction: {max: 0.10}}
  mocap_cmu_131:
    {mae_deg: {max: 18.8}, mpjpe_mm: {max: 233}, lost_fraction: {max: 1.00}}
  one_arm_clutter:
    {mae_deg: {max: 2.4}, mpjpe_mm: {max: 22}, pck3d: {min: 0.86}, lost_fraction: {max: 0.10}}
  one_arm_plain:
    {mae_deg: {max: 2.4}, mpjpe_mm: {max: 24}, pck3d: {min: 0.83}, lost_fraction: {max: 0.10}}
  reach_out_of_plane:
    {mae_deg: {max: 4.6}, mpjpe_mm: {max: 27}, pck3d: {min: 0.76}, lost_fraction: {max: 0.10}}
  two_arms_clutter:
    {mae_deg: {max: 26.8}, mpjpe_mm: {max: 240}, pck3d: {min: 0.25}, lost_fraction: {max: 0.82}}
  two_arms_mild_clutter:
    {mae_deg: {max: 4.4}, mpjpe_mm: {max: 45}, pck3d: {min: 0.72}, lost_fraction: {max: 0.17}}
