# Self-occlusion: the forearms cross in front of the torso and of each other,
# so whole limbs disappear behind others for many frames.
name: arms_crossing
description: Both forearms fold across the chest, crossing each other.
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
      keyframes: [[0, 5], [2, 45], [4, 60], [6, 40], [8, 65], [10, 30], [12, 5]]
    r_shoulder_abd:
      keyframes: [[0, 10], [2, -10], [4, -25], [6, 0], [8, -30], [10, -5], [12, 10]]
    r_shoulder_rot:
      keyframes: [[0, 0], [2, 40], [4, 60], [6, 30], [8, 70], [10, 35], [12, 0]]
    r_elbow_flex:
      keyframes: [[0, 15], [2, 80], [4, 110], [6, 70], [8, 120], [10, 60], [12, 15]]
    l_shoulder_flex:
      keyframes: [[0, 5], [2.5, 50], [4.5, 65], [6.5, 35], [8.5, 60], [10.5, 25], [12, 5]]
    l_shoulder_abd:
      keyframes: [[0, 10], [2.5, -15], [4.5, -30], [6.5, -5], [8.5, -25], [10.5, 0], [12, 10]]
    l_shoulder_rot:
      keyframes: [[0, 0], [2.5, 50], [4.5, 65], [6.5, 40], [8.5, 60], [10.5, 20], [12, 0]]
    l_elbow_flex:
      keyframes: [[0, 15], [2.5, 95], [4.5, 115], [6.5, 80], [8.5, 110], [10.5, 50], [12, 15]]
