# Generalisation variant of scenes/suite/two_arms_mild_clutter.yaml (same
# motion, clothing and seed); only what follows differs.
# Sleeves and shirt in the wall's colour over heavy clutter: the arms' outlines
# are faint wherever the clutter does not pass behind them. A known failure.
name: camouflage
description: two_arms_mild_clutter with clothing in the colour of a heavily cluttered wall.
seed: 7
fps: 15
frames: 180
size: [640, 480]
lighting:
  ambient: 0.4
  key: {direction: [-0.3, 0.5, 1.0], colour: [1.0, 0.97, 0.92], intensity: 0.8}
motion:
  units: deg
  initial: {r_shoulder_abd: 20, l_shoulder_abd: 20, r_elbow_flex: 30, l_elbow_flex: 30}
  dofs:
    r_shoulder_flex:
      keyframes: [[0, 10], [3, 60], [6, 20], [9, 70], [12, 15]]
    r_shoulder_abd:
      keyframes: [[0, 20], [2, 50], [5, 30], [8, 70], [12, 25]]
    r_shoulder_rot:
      sines: [{amplitude: 15, period_s: 5}]
    r_elbow_flex:
      keyframes: [[0, 30], [2.5, 80], [5, 40], [7.5, 100], [12, 35]]
    l_shoulder_flex:
      keyframes: [[0, 15], [2, 45], [4.5, 75], [7, 30], [10, 60], [12, 20]]
    l_shoulder_abd:
      keyframes: [[0, 20], [3, 60], [6, 25], [9, 45], [12, 20]]
    l_shoulder_rot:
      sines: [{amplitude: 10, period_s: 6, phase: 90}]
    l_elbow_flex:
      keyframes: [[0, 30], [3, 90], [6, 50], [9, 110], [12, 40]]
appearance:
  right_sleeve: {pattern: plain, colour: [0.3, 0.35, 0.5]}
  left_sleeve: {pattern: noise, colour: [0.3, 0.35, 0.5], colour2: [0.5, 0.5, 0.6]}
  shirt: {pattern: plain, colour: [0.32, 0.36, 0.5]}
background:
  type: clutter
  colour: [0.3, 0.35, 0.5]
  clutter: {density: 1.6}
