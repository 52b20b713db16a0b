# Self-occlusion: the left forearm folds across the chest and the right one
# crosses in front of it twice, so whole limbs disappear behind others for
# many frames. The forearms pass in front of each other; they never
# interpenetrate (tests/synth/plausibility_test.cc).
name: arms_crossing
description: Both forearms fold across the chest, the right crossing in front of the left.
seed: 31
fps: 15
frames: 180
size: [640, 480]
lighting:
  ambient: 0.35
  key: {direction: [-0.3, 0.6, 1.0], intensity: 0.85}
appearance:
  right_sleeve: {pattern: plain, colour: [0.85, 0.6, 0.1]}
  left_sleeve: {pattern: stripes, colour: [0.1, 0.3, 0.6], colour2: [0.9, 0.9, 0.9], scale: 0.03}
  shirt: {pattern: plain, colour: [0.25, 0.25, 0.28]}
background:
  type: clutter
  colour: [0.6, 0.6, 0.58]
  clutter: {density: 0.5}
motion:
  units: deg
  initial: {r_shoulder_abd: 10, l_shoulder_abd: 10, r_elbow_flex: 15, l_elbow_flex: 15}
  dofs:
    r_shoulder_flex:
      keyframes: [[0, 5], [2, 20], [4, 53], [6, 30], [8, 50], [10, 25], [12, 5]]
    r_shoulder_abd:
      keyframes: [[0, 10], [2, 5], [4, -6], [6, 0], [8, -6], [10, 5], [12, 10]]
    r_shoulder_rot:
      keyframes: [[0, 0], [2, 10], [4, 57], [6, 15], [8, 55], [10, 10], [12, 0]]
    r_elbow_flex:
      keyframes: [[0, 15], [2, 30], [4, 66], [6, 35], [8, 64], [10, 30], [12, 15]]
    l_shoulder_flex:
      keyframes: [[0, 5], [2, 11], [4, 11], [6, 12], [8, 11], [10, 11], [12, 5]]
    l_shoulder_abd:
      keyframes: [[0, 10], [2, -3], [4, -3], [6, -3], [8, -3], [10, -3], [12, 10]]
    l_shoulder_rot:
      keyframes: [[0, 0], [2, 67], [4, 67], [6, 64], [8, 67], [10, 67], [12, 0]]
    l_elbow_flex:
      keyframes: [[0, 15], [2, 117], [4, 117], [6, 112], [8, 117], [10, 117], [12, 15]]
