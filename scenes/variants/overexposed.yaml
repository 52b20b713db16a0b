# Generalisation variant of scenes/suite/two_arms_mild_clutter.yaml (same
# motion, clothing and seed); only what follows differs.
# Overexposure: 2.2 times the light before encoding, so the bright wall,
# the shirt's highlights and the skin clip to white.
name: overexposed
description: two_arms_mild_clutter overexposed 2.2 times, the wall and the shirt clipped to white.
seed: 7
fps: 15
frames: 180
size: [640, 480]
lighting:
  ambient: 0.4
  key: {direction: [-0.3, 0.5, 1.0], colour: [1.0, 0.97, 0.92], intensity: 0.8}
appearance:
  right_sleeve: {pattern: stripes, colour: [0.15, 0.3, 0.7], colour2: [0.85, 0.85, 0.9], scale: 0.035}
  left_sleeve: {pattern: stripes, colour: [0.15, 0.3, 0.7], colour2: [0.85, 0.85, 0.9], scale: 0.035}
  shirt: {pattern: plain, colour: [0.2, 0.35, 0.75]}
background:
  type: clutter
  colour: [0.62, 0.6, 0.55]
  clutter: {density: 0.5}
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
effects:
  exposure: 2.2
