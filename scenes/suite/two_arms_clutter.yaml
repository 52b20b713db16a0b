# The paper's experiment: both arms, 8 DOF, over a cluttered office wall with
# a bookshelf and a plant beside the person.
name: two_arms_clutter
description: Both arms move independently (8 DOF) over clutter with props.
seed: 21
fps: 15
frames: 225
size: [640, 480]
lighting:
  ambient: 0.35
  key: {direction: [0.4, 0.7, 1.0], colour: [1.0, 0.95, 0.88], intensity: 0.85}
appearance:
  right_sleeve: {pattern: noise, colour: [0.35, 0.2, 0.55], colour2: [0.2, 0.1, 0.35], scale: 0.04}
  left_sleeve: {pattern: noise, colour: [0.35, 0.2, 0.55], colour2: [0.2, 0.1, 0.35], scale: 0.04}
  shirt: {pattern: stripes, colour: [0.35, 0.2, 0.55], colour2: [0.9, 0.9, 0.85], scale: 0.05}
background:
  type: clutter
  colour: [0.6, 0.58, 0.52]
  clutter: {density: 1.0}
props:
  - file: ../props/bookshelf.obj
    position: [-1.1, -1.0, -0.6]
    rotation_deg: [0, 10, 0]
  - file: ../props/plant_pot.ply
    position: [0.9, -1.0, -0.3]
motion:
  units: deg
  initial: {r_shoulder_abd: 15, l_shoulder_abd: 15, r_elbow_flex: 20, l_elbow_flex: 20}
  dofs:
    r_shoulder_flex:
      keyframes: [[0, 0], [2, 40], [4, 85], [6, 30], [8, 60], [10, 10], [12.5, 70], [15, 5]]
    r_shoulder_abd:
      keyframes: [[0, 15], [3, 70], [5, 35], [7, 90], [9.5, 40], [12, 75], [15, 15]]
    r_shoulder_rot:
      sines: [{amplitude: 25, period_s: 6}]
    r_elbow_flex:
      keyframes: [[0, 20], [2.5, 90], [4.5, 50], [7, 120], [9, 30], [11.5, 95], [15, 20]]
    l_shoulder_flex:
      keyframes: [[0, 0], [2.5, 60], [5, 20], [7.5, 90], [10, 45], [12.5, 15], [15, 0]]
    l_shoulder_abd:
      keyframes: [[0, 15], [2, 45], [4.5, 85], [7, 30], [9, 60], [12, 100], [15, 15]]
    l_shoulder_rot:
      sines: [{amplitude: 20, period_s: 5, phase: 60}]
    l_elbow_flex:
      keyframes: [[0, 20], [3, 100], [5.5, 40], [8, 80], [10.5, 130], [13, 50], [15, 20]]
