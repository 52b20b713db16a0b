# Accuracy gate of the full benchmark suite (docs/metrics.md, docs/bench.md),
# read by `qmocap-bench scenes/suite` (every scene at full length, 640x480,
# tracker defaults, 500 particles, 2 threads; seed 1 unless --seed).
# The quick CI gate has its own file, thresholds-quick.yaml.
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
#   arms_crossing           6.47/ 6.37/ 5.94       58.3/  55.3/  54.2     0.502        0.061
#   distractor              2.43/ 2.92/ 2.67       19.6/  24.6/  24.1     0.882        0.028
#   fast_blur              21.02/23.59/23.22      232.3/ 248.6/ 260.0     0.298        0.953
#   low_light_noise         3.14/ 2.61/ 2.51       17.6/  16.8/  16.3     0.974        0.000
#   mocap_cmu_131          15.17/14.52/14.16      194.2/ 190.2/ 184.5     0.091        0.920
#   one_arm_clutter         1.99/ 1.96/ 1.97       16.6/  15.4/  17.2     0.942        0.000
#   one_arm_plain           1.62/ 2.07/ 1.68       13.5/  17.8/  14.3     0.951        0.000
#   reach_out_of_plane      2.31/ 2.42/ 2.94       14.6/  15.0/  15.5     0.943        0.000
#   two_arms_clutter       16.39/13.73/12.80      121.8/ 106.2/ 100.2     0.543        0.636
#   two_arms_mild_clutter   1.98/ 2.25/ 2.59       18.3/  20.3/  23.7     0.886        0.000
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
    {mae_deg: {max: 8.1}, mpjpe_mm: {max: 73}, pck3d: {min: 0.40}, lost_fraction: {max: 0.15}}
  distractor:
    {mae_deg: {max: 3.7}, mpjpe_mm: {max: 31}, pck3d: {min: 0.78}, lost_fraction: {max: 0.13}}
  fast_blur:
    {mae_deg: {max: 25.1}, mpjpe_mm: {max: 281}, pck3d: {min: 0.19}}
  low_light_noise:
    {mae_deg: {max: 4.0}, mpjpe_mm: {max: 22}, pck3d: {min: 0.87}, lost_fraction: {max: 0.10}}
  mocap_cmu_131:
    {mae_deg: {max: 18.8}, mpjpe_mm: {max: 233}, lost_fraction: {max: 1.00}}
  one_arm_clutter:
    {mae_deg: {max: 2.4}, mpjpe_mm: {max: 21}, pck3d: {min: 0.86}, lost_fraction: {max: 0.10}}
  one_arm_plain:
    {mae_deg: {max: 2.3}, mpjpe_mm: {max: 19}, pck3d: {min: 0.87}, lost_fraction: {max: 0.10}}
  reach_out_of_plane:
    {mae_deg: {max: 3.7}, mpjpe_mm: {max: 20}, pck3d: {min: 0.84}, lost_fraction: {max: 0.10}}
  two_arms_clutter:
    {mae_deg: {max: 20.5}, mpjpe_mm: {max: 153}, pck3d: {min: 0.44}, lost_fraction: {max: 0.74}}
  two_arms_mild_clutter:
    {mae_deg: {max: 3.3}, mpjpe_mm: {max: 30}, pck3d: {min: 0.78}, lost_fraction: {max: 0.10}}
