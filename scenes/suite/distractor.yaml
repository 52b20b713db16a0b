# A moving distractor: an orange ball swings behind and beside the person
# (skin-like hue, edges of its own), over a static shelf and plant.
name: distractor
description: Two arms with a swinging ball passing behind the person.
seed: 61
fps: 15
frames: 180
size: [640, 480]
lighting:
  ambient: 0.35
  key: {direction: [-0.4, 0.6, 1.0], intensity: 0.85}
appearance:
  right_sleeve: {pattern: plain, colour: [0.2, 0.2, 0.22]}
  left_sleeve: {pattern: plain, colour: [0.2, 0.2, 0.22]}
  shirt: {pattern: noise, colour: [0.25, 0.25, 0.3], colour2: [0.4, 0.4, 0.45], scale: 0.05}
background:
  type: clutter
  colour: [0.65, 0.65, 0.6]
  clutter: {density: 0.5}
props:
  - file: ../props/ball.gltf
    position: [0.0, 0.1, -0.45]
    scale: 1.4
    motion: {amplitude: [0.9, 0.25, 0.0], period_s: 5.0, phase: 1.5708, spin_deg_per_s: 90}
  - file: ../props/bookshelf.obj
    position: [1.0, -1.0, -0.7]
    rotation_deg: [0, -15, 0]
  - file: ../props/plant_pot.ply
    position: [-0.95, -1.0, -0.4]
motion:
  units: deg
  initial: {r_shoulder_abd: 15, l_shoulder_abd: 15, r_elbow_flex: 30, l_elbow_flex: 30}
  dofs:
    r_shoulder_flex:
      keyframes: [[0, 5], [3, 55], [6, 20], [9, 70], [12, 5]]
    r_shoulder_abd:
      keyframes: [[0, 15], [2, 55], [5, 25], [8, 75], [12, 15]]
    r_elbow_flex:
      keyframes: [[0, 30], [2.5, 90], [5.5, 40], [8, 110], [12, 30]]
    l_shoulder_flex:
      keyframes: [[0, 5], [2.5, 40], [5, 75], [8, 25], [12, 5]]
    l_shoulder_abd:
      keyframes: [[0, 15], [3, 65], [6, 30], [9, 55], [12, 15]]
    l_elbow_flex:
      keyframes: [[0, 30], [3.5, 100], [6.5, 45], [9.5, 95], [12, 30]]
