# One arm (4 DOF) moving in the image plane over a plain wall: the easiest
# case. The left arm hangs still and is fixed in the model.
name: one_arm_plain
description: Right arm raises and bends in the frontal plane, plain background.
seed: 11
fps: 15
frames: 150
size: [640, 480]
model:
  fixed: [l_shoulder_flex, l_shoulder_abd, l_shoulder_rot, l_elbow_flex]
lighting:
  ambient: 0.4
  key: {direction: [-0.2, 0.4, 1.0], intensity: 0.75}
appearance:
  right_sleeve: {pattern: plain, colour: [0.75, 0.12, 0.12]}
  left_sleeve: {pattern: plain, colour: [0.75, 0.12, 0.12]}
  shirt: {pattern: plain, colour: [0.7, 0.1, 0.12]}
background:
  type: plain
  colour: [0.55, 0.6, 0.66]
motion:
  units: deg
  initial: {r_shoulder_abd: 25, r_shoulder_rot: 80, r_elbow_flex: 20, l_shoulder_abd: 8}
  dofs:
    r_shoulder_abd:
      keyframes: [[0, 25], [2.5, 80], [4.5, 45], [7, 110], [9, 60], [10, 40]]
    r_elbow_flex:
      keyframes: [[0, 20], [2, 70], [4, 30], [6, 100], [8, 45], [10, 25]]
