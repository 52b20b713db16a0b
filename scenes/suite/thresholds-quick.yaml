# Accuracy gate of the quick suite (docs/metrics.md, docs/bench.md), named by
# quick.yaml and read by `qmocap-bench scenes/suite --quick` in `make test`
# (every scene, first 60 frames, 640x480, tracker defaults, 500 particles,
# seed 1). The full suite has its own file, thresholds.yaml.
#
# Every bound comes from measured results of the tracker it guards, never
# raised to make a failing run pass. Measured 2026-12-25 with seeds 1, 2 and 3
# (the seed spread shows how far a change that only reshuffles random numbers
# moves each figure), last after fixed-lag smoothing of the estimate
# (filter.smoothing_lag 4) became the default, then again after the
# stabilisation of the shoulder rotations (prior.lambda2 1 towards the initial
# pose, docs/tracker.md) did, again after the local search (filter.search,
# docs/tracker.md) did, and again after its hand-colour proposals
# (filter.search.hand_proposals) did; each of the last two changes fast_blur
# and mocap_cmu_131 only, the other eight bit for bit. Each bound is the
# smaller (for PCK3D the larger) of its earlier value and the margin rule below
# applied to these figures, so no bound rose (mocap_cmu_131's fell with the
# proposals: 15.8 -> 14.7 deg, 213 -> 205 mm). One figure lies above its
# bounds: reach_out_of_plane on seed 3 (5.36 deg, 30.5 mm, PCK3D 0.750, against
# 4.8, 26 and 0.76; seeds 1, 2, 4, 5 and 6 give 2.16, 2.12, 2.88, 3.80 and 2.93
# deg). fast_blur's lost fraction on seed 2, 0.967 against 0.94 with the search
# alone, is 0.883 with the proposals. The gate runs seed 1.
#
#   scene                   MAE deg (s1/s2/s3)    MPJPE mm (s1/s2/s3)   PCK3D (min)  lost (max)
#   arms_crossing           7.02/ 6.86/ 7.81        67.3/  68.1/  74.1     0.394        0.100
#   distractor              1.84/ 1.86/ 1.61        14.8/  13.9/  12.3     0.953        0.000
#   fast_blur              14.81/15.10/16.22       191.5/ 197.5/ 206.6     0.242        0.883
#   low_light_noise         1.74/ 1.29/ 1.40        13.4/  11.1/  11.3     0.994        0.000
#   mocap_cmu_131          11.74/11.61/11.00       163.5/ 150.1/ 151.9     0.111        0.900
#   one_arm_clutter         1.32/ 1.41/ 1.18        11.7/  11.7/  10.0     0.989        0.000
#   one_arm_plain           1.20/ 1.04/ 1.05        12.6/  11.2/  10.2     0.989        0.000
#   reach_out_of_plane      2.16/ 2.12/ 5.36        16.4/  14.1/  30.5     0.750        0.000
#   two_arms_clutter        4.35/ 3.90/ 3.03        48.0/  38.2/  34.8     0.719        0.117
#   two_arms_mild_clutter   2.38/ 1.95/ 2.25        20.3/  17.6/  19.9     0.933        0.000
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
    {mae_deg: {max: 2.4}, mpjpe_mm: {max: 19}, pck3d: {min: 0.85}, lost_fraction: {max: 0.10}}
  fast_blur:
    {mae_deg: {max: 20.1}, mpjpe_mm: {max: 236}, pck3d: {min: 0.21}, lost_fraction: {max: 0.94}}
  low_light_noise:
    {mae_deg: {max: 2.2}, mpjpe_mm: {max: 17}, pck3d: {min: 0.89}, lost_fraction: {max: 0.10}}
  mocap_cmu_131:
    {mae_deg: {max: 14.7}, mpjpe_mm: {max: 205}, lost_fraction: {max: 0.99}}
  one_arm_clutter:
    {mae_deg: {max: 1.8}, mpjpe_mm: {max: 15}, pck3d: {min: 0.88}, lost_fraction: {max: 0.10}}
  one_arm_plain:
    {mae_deg: {max: 1.6}, mpjpe_mm: {max: 16}, pck3d: {min: 0.90}, lost_fraction: {max: 0.10}}
  reach_out_of_plane:
    {mae_deg: {max: 4.8}, mpjpe_mm: {max: 26}, pck3d: {min: 0.76}, lost_fraction: {max: 0.10}}
  two_arms_clutter:
    {mae_deg: {max: 5.2}, mpjpe_mm: {max: 61}, pck3d: {min: 0.61}, lost_fraction: {max: 0.22}}
  two_arms_mild_clutter:
    {mae_deg: {max: 2.5}, mpjpe_mm: {max: 21}, pck3d: {min: 0.88}, lost_fraction: {max: 0.10}}
