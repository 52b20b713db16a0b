# Real motion at its natural pace: CMU clip 102_01 retargeted onto the model
# (docs/retargeting.md) with the joints found by the automatic mapping (no
# `mapping` key), rendered at 30 frames/s. Not part of the suite: the
# tracker does not hold it yet (README.md, "Results").
name: mocap_cmu_102_natural
description: CMU 102_01 at its natural pace (30 frames/s), joints found by the automatic mapping.
seed: 5
fps: 30
frames: 69
size: [640, 480]
lighting:
  ambient: 0.35
  key: {direction: [0.4, 0.6, 1.0], intensity: 0.85}
appearance:
  right_sleeve: {pattern: plain, colour: [0.2, 0.5, 0.3]}
  left_sleeve: {pattern: plain, colour: [0.2, 0.5, 0.3]}
  shirt: {pattern: plain, colour: [0.7, 0.7, 0.75]}
background:
  type: clutter
  colour: [0.5, 0.45, 0.4]
  clutter: {density: 0.5}
motion:
  type: bvh
  file: ../motion/cmu_102_01.bvh
  start_s: 0.0
  speed: 1.0
camera:
  look_at: {eye: [0.6, 0.3, 2.6], target: [0.0, -0.15, 0.0]}
