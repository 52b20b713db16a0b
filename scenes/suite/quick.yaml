# The quick CI subset of the suite, read by the bench runner: these scenes,
# rendered with `qmocap-synth SCENE -o DIR --frames N --size WxH`.
# Not a scene file itself (see scenes/README.md, "The quick subset").
scenes: [one_arm_plain, two_arms_mild_clutter, arms_crossing, mocap_cmu_131]
frames: 40
size: [320, 240]
