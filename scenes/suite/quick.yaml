# The quick CI subset of the suite, read by the bench runner: these scenes,
# rendered with `qmocap-synth SCENE -o DIR --frames N --size WxH`.
# Not a scene file itself (see scenes/README.md, "The quick subset").
# Every scene at its own size, cut to its first 60 frames: about 40 s in all
# on 2 cores, synthesis included.
scenes: [one_arm_plain, one_arm_clutter, reach_out_of_plane, two_arms_mild_clutter,
         two_arms_clutter, arms_crossing, fast_blur, low_light_noise, distractor,
         mocap_cmu_131]
frames: 60
size: [640, 480]
# The gate for this configuration (bounds measured on it).
thresholds: thresholds-quick.yaml
