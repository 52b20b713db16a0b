# qmocap-track configuration: every parameter with its default value.
# docs/tracker.md explains each one and the paper equation it maps to.
particles: 500            # N, section V
seed: 1                   # --seed overrides

filter:                   # section IV, eq. (11)
  resample: always        # always | ess
  ess_threshold: 0.5      # with resample: ess, resample when ESS < this * N
  estimate: mean          # mean (circular weighted mean) | map
  ar_damping: 0.5         # a in x_{k+1} = x_k + a (x_k - x_{k-1}) + w
  process_noise_deg:      # standard deviation of w per DOF, degrees
    default: 2.4
    r_elbow_flex: 3.2
    l_elbow_flex: 3.2
  estimate_fraction: 0.0  # beyond-paper: share of particles drawn around the last estimate
  estimate_noise_scale: 1.0
  wide_fraction: 0.0      # beyond-paper: share of particles with wider process noise
  wide_noise_scale: 3.0   # their noise, times the process noise
  flip_fraction: 0.0      # beyond-paper: per-arm probability of a kinematic depth flip
  flip_prior: 0.002       # prior probability of a flip per frame and arm (weight correction)
  layers: 1               # beyond-paper: annealed layers (1 = plain SIR)
  anneal_rate: 0.5        # beta_l = anneal_rate^(layers-1-l)
  anneal_noise: 0.5       # diffusion before layer l: process_noise * anneal_noise^l
  partitioned: true       # beyond-paper: resample each arm by its own cost terms
  smoothing_lag: 4        # beyond-paper: frame k's estimate from frame k+4's weights (0 = none, live)
  search:                 # beyond-paper: local search from each arm's best particle after the weighting
    rounds: 3             # rounds of candidates (0 = off)
    candidates: 32        # poses per round, both arms moved in each
    scale: 4.0            # their spread, times the process noise (halved after a round that finds nothing)
    min_gain: 2.0         # an arm takes the search's pose only if it costs this much less than its best particle
    share: 0.05           # the share of particles, ranked worst by that arm, that take it
    hand_proposals:       # beyond-paper: candidates from the hands' colour, weighed before the rounds
      enabled: true
      peaks: 2            # colour peaks proposed per arm and frame
      ratio_cap: 8.0      # cap on a pixel's reference / frame colour-probability ratio
      min_score: 1.0      # least mean capped ratio over a hand-sized window for a peak
      step_px: 2          # sampling step of the score map, pixels
      swivel_rad: 0.0     # each pose also with the elbow swung by this much either way about the shoulder-hand axis (0 = off)
      skip_hand_fraction: 0.5   # no peak within this many hand lengths of an estimated hand

features:                 # sections IV-A and IV-C
  blur_sigma_px: 1.0
  canny_low: 40.0
  canny_high: 100.0
  colour_edges: false     # beyond-paper: Canny on the colour gradient (for limbs of the background's brightness)
  moving_canny_scale: 1.0  # beyond-paper: also edges at this times the thresholds where the frame changed (1 = off)
  motion_blur_px: 4       # ... within this many pixels of a change
  motion_noise_factor: 5.0  # ... of more than this times the frame's median change
  dt_truncate_px: 20.0
  dt_mask: 3              # 3, 5 or 0 (exact)
  motion: normal_flow     # none | normal_flow | difference | farneback
  normal_flow_px: 0.3
  motion_min_diff: 6.0
  min_gradient: 4.0
  motion_dilate_px: 1
  scale: auto             # processing resolution: auto | a factor in (0, 2]
  reference_px_per_m: 220.0  # auto: resize when the person is 1.25x off this
  gain: auto              # grey-level gain: auto (brighten very dark input) | a factor in (0, 8]
  auto_gain_below: 128.0  # auto: brighten when frame 0's 99th percentile grey level is below this
  auto_gain_level: 200.0  # auto: ... bringing that percentile up to this level

edges:                    # eqs. (12) and (13)
  sample_step_px: 4.0
  k_ch: 4.0
  k_of: 0.5
  hidden_cost_px: 4.0
  static_parts: false
  orientation_tolerance_deg: 30.0   # beyond-paper: oriented matching (0 = off)
  orientation_mismatch_px: 10.0

colour:                   # section IV-B
  enabled: true
  bins: 4                 # N_b
  soft_bins: false        # beyond-paper: each value shared between its two nearest bins
  k_bh: 1.0
  lambda1: 1.0            # eq. (16)
  grid_along: 6
  grid_across: 4
  width_fraction: 0.7

prior:                    # eq. (14)
  k_s: 1.0
  dof_weight: {default: 0.0, r_shoulder_rot: 1.0, l_shoulder_rot: 1.0}   # per-DOF factor on k_s
  lambda2: 1.0            # eq. (16); the paper's experiments used 0 (off)
  extension_k: 20.0       # beyond-paper: k_ext min(0, shoulder_flex)^2 per arm (0 = off)
  extension_from_init: true   # the charge starts where frame 0 holds an arm back, if it does
  target: initial         # x_def: initial (frame 0's pose) | rest (model rest_pose) | last (last estimate)

collision:                # eq. (15)
  lambda3: 5.0            # eq. (16)
  margin_m: 0.03
  samples: 6

projection:               # section III
  ellipse_segments: 24
  cap_arcs: true
