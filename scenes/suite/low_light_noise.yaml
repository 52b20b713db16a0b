# A dim room: weak key light, strong sensor noise and JPEG artefacts, as from
# a cheap webcam in the evening.
name: low_light_noise
description: Two arms in low light with Gaussian noise and JPEG degradation.
seed: 51
fps: 15
frames: 150
size: [640, 480]
lighting:
  ambient: 0.15
  ambient_colour: [0.9, 0.9, 1.0]
  key: {direction: [0.6, 0.8, 0.6], colour: [1.0, 0.85, 0.65], intensity: 0.45}
appearance:
  right_sleeve: {pattern: stripes, colour: [0.7, 0.7, 0.72], colour2: [0.3, 0.3, 0.35], scale: 0.04}
  left_sleeve: {pattern: stripes, colour: [0.7, 0.7, 0.72], colour2: [0.3, 0.3, 0.35], scale: 0.04}
  shirt: {pattern: plain, colour: [0.6, 0.6, 0.62]}
background:
  type: clutter
  colour: [0.5, 0.48, 0.45]
  brightness: 0.5
  clutter: {density: 0.7}
effects:
  exposure: 1.3
  gamma: 2.2
  noise_sigma: 7
  jpeg_quality: 60
motion:
  units: deg
  initial: {r_shoulder_abd: 20, l_shoulder_abd: 20, r_elbow_flex: 40, l_elbow_flex: 40}
  dofs:
    r_shoulder_flex:
      keyframes: [[0, 10], [3, 50], [6, 20], [10, 10]]
    r_shoulder_abd:
      keyframes: [[0, 20], [2.5, 60], [5.5, 30], [8, 80], [10, 20]]
    r_elbow_flex:
      keyframes: [[0, 40], [3, 100], [6, 50], [8.5, 90], [10, 40]]
    l_shoulder_flex:
      keyframes: [[0, 10], [2.5, 40], [5, 70], [7.5, 20], [10, 10]]
    l_shoulder_abd:
      keyframes: [[0, 20], [3, 50], [6, 20], [8.5, 60], [10, 20]]
    l_elbow_flex:
      keyframes: [[0, 40], [2, 90], [5, 30], [8, 110], [10, 40]]
