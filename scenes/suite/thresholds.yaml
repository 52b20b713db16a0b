# Accuracy gate of the full benchmark suite (docs/metrics.md, docs/bench.md),
# read by `qmocap-bench scenes/suite` (every scene at full length, 640x480,
# tracker defaults, 500 particles, 2 threads; seed 1 unless --seed).
# The quick CI gate has its own file, thresholds-quick.yaml.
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
# applied to these figures, so no bound rose (mocap_cmu_131's MPJPE bound fell
# with the proposals, 228 -> 223 mm):
#
#   scene                   MAE deg (s1/s2/s3)    MPJPE mm (s1/s2/s3)   PCK3D (min)  lost (max)
#   arms_crossing           7.42/ 7.02/ 7.55        70.3/  66.4/  71.1     0.416        0.033
#   distractor              1.97/ 2.08/ 2.05        16.7/  16.2/  16.3     0.943        0.000
#   fast_blur              17.81/18.38/19.58       231.3/ 236.7/ 249.9     0.201        0.947
#   low_light_noise         2.03/ 2.19/ 2.31        13.6/  14.6/  13.8     0.987        0.000
#   mocap_cmu_131          12.58/12.51/13.52       178.2/ 167.6/ 175.7     0.109        0.893
#   one_arm_clutter         1.47/ 1.71/ 1.72        13.8/  13.5/  13.7     0.956        0.000
#   one_arm_plain           1.39/ 1.40/ 1.31        13.7/  13.1/  12.9     0.967        0.000
#   reach_out_of_plane      2.24/ 1.92/ 3.33        13.7/  13.0/  18.1     0.913        0.000
#   two_arms_clutter        4.12/ 3.95/ 3.85        26.7/  25.6/  25.7     0.890        0.031
#   two_arms_mild_clutter   1.99/ 1.85/ 2.18        17.0/  16.2/  19.0     0.925        0.000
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
    {mae_deg: {max: 8.1}, mpjpe_mm: {max: 73}, pck3d: {min: 0.40}, lost_fraction: {max: 0.14}}
  distractor:
    {mae_deg: {max: 2.7}, mpjpe_mm: {max: 21}, pck3d: {min: 0.84}, lost_fraction: {max: 0.10}}
  fast_blur:
    {mae_deg: {max: 24.2}, mpjpe_mm: {max: 281}, pck3d: {min: 0.19}}
  low_light_noise:
    {mae_deg: {max: 2.9}, mpjpe_mm: {max: 19}, pck3d: {min: 0.88}, lost_fraction: {max: 0.10}}
  mocap_cmu_131:
    {mae_deg: {max: 16.5}, mpjpe_mm: {max: 223}, lost_fraction: {max: 1.00}}
  one_arm_clutter:
    {mae_deg: {max: 2.2}, mpjpe_mm: {max: 18}, pck3d: {min: 0.86}, lost_fraction: {max: 0.10}}
  one_arm_plain:
    {mae_deg: {max: 1.8}, mpjpe_mm: {max: 18}, pck3d: {min: 0.87}, lost_fraction: {max: 0.10}}
  reach_out_of_plane:
    {mae_deg: {max: 3.7}, mpjpe_mm: {max: 20}, pck3d: {min: 0.84}, lost_fraction: {max: 0.10}}
  two_arms_clutter:
    {mae_deg: {max: 5.2}, mpjpe_mm: {max: 34}, pck3d: {min: 0.79}, lost_fraction: {max: 0.14}}
  two_arms_mild_clutter:
    {mae_deg: {max: 2.8}, mpjpe_mm: {max: 24}, pck3d: {min: 0.82}, lost_fraction: {max: 0.10}}
