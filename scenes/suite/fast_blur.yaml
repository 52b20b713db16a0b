# Fast waving (up to about 5 rad/s at the elbow) with motion blur from a
# half-open shutter: edges smear and move far between frames.
name: fast_blur
description: Fast two-arm waving with motion blur (7 sub-frames).
seed: 41
fps: 15
frames: 150
size: [640, 480]
lighting:
  ambient: 0.4
  key: {direction: [0.2, 0.5, 1.0], intensity: 0.8}
appearance:
  right_sleeve: {pattern: plain, colour: [0.1, 0.55, 0.6]}
  left_sleeve: {pattern: plain, colour: [0.1, 0.55, 0.6]}
  shirt: {pattern: checks, colour: [0.9, 0.9, 0.88], colour2: [0.1, 0.55, 0.6], scale: 0.06}
background:
  type: clutter
  colour: [0.58, 0.55, 0.5]
  clutter: {density: 0.6}
effects:
  motion_blur: {samples: 7, shutter: 0.5}
motion:
  units: deg
  initial: {r_shoulder_abd: 70, l_shoulder_abd: 70, r_shoulder_rot: 60, l_shoulder_rot: 60, r_elbow_flex: 60, l_elbow_flex: 60}
  dofs:
    r_shoulder_abd:
      keyframes: [[0, 70], [10, 70]]
      sines: [{amplitude: 20, period_s: 2.0}]
    r_elbow_flex:
      keyframes: [[0, 60], [10, 60]]
      sines: [{amplitude: 40, period_s: 0.9}]
    l_shoulder_abd:
      keyframes: [[0, 70], [10, 70]]
      sines: [{amplitude: 20, period_s: 2.3, phase: 90}]
    l_elbow_flex:
      keyframes: [[0, 60], [10, 60]]
      sines: [{amplitude: 40, period_s: 1.1, phase: 45}]
    r_shoulder_flex:
      sines: [{amplitude: 15, period_s: 3}]
    l_shoulder_flex:
      sines: [{amplitude: 15, period_s: 3.4, phase: 30}]
