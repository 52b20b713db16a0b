# Reaching toward and away from the camera: the hand's depth changes by half
# a metre while its image moves little, the case a single camera sees worst.
name: reach_out_of_plane
description: Right arm reaches toward the camera and back, left arm fixed.
seed: 13
fps: 15
frames: 180
size: [640, 480]
model:
  fixed: [l_shoulder_flex, l_shoulder_abd, l_shoulder_rot, l_elbow_flex]
lighting:
  ambient: 0.35
  key: {direction: [-0.5, 0.6, 0.8], intensity: 0.85}
appearance:
  right_sleeve: {pattern: checks, colour: [0.1, 0.45, 0.25], colour2: [0.05, 0.2, 0.1], scale: 0.03}
  left_sleeve: {pattern: checks, colour: [0.1, 0.45, 0.25], colour2: [0.05, 0.2, 0.1], scale: 0.03}
  shirt: {pattern: noise, colour: [0.8, 0.78, 0.7], colour2: [0.6, 0.6, 0.55], scale: 0.05}
background:
  type: clutter
  colour: [0.5, 0.5, 0.55]
  clutter: {density: 0.6}
motion:
  units: deg
  initial: {r_shoulder_flex: 15, r_shoulder_abd: 15, r_elbow_flex: 100, l_shoulder_abd: 8, l_elbow_flex: 15}
  dofs:
    r_shoulder_flex:
      keyframes: [[0, 15], [2, 80], [3.5, 75], [5.5, 20], [7.5, 90], [9, 85], [12, 15]]
    r_shoulder_abd:
      keyframes: [[0, 15], [2, 5], [5.5, 25], [7.5, 0], [12, 15]]
    r_shoulder_rot:
      sines: [{amplitude: 10, period_s: 4}]
    r_elbow_flex:
      keyframes: [[0, 100], [2, 15], [3.5, 20], [5.5, 110], [7.5, 10], [9, 25], [12, 100]]
