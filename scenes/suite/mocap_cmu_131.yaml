# Real human motion: CMU clip 131_03 retargeted onto the model by inverse
# kinematics on the joint directions (docs/retargeting.md).
name: mocap_cmu_131
description: Motion capture (CMU 131_03) driving both arms over mild clutter.
seed: 71
fps: 15
frames: 150
size: [640, 480]
lighting:
  ambient: 0.38
  key: {direction: [0.3, 0.6, 1.0], intensity: 0.8}
appearance:
  right_sleeve: {pattern: stripes, colour: [0.6, 0.15, 0.35], colour2: [0.95, 0.9, 0.9], scale: 0.03}
  left_sleeve: {pattern: stripes, colour: [0.6, 0.15, 0.35], colour2: [0.95, 0.9, 0.9], scale: 0.03}
  shirt: {pattern: plain, colour: [0.9, 0.88, 0.85]}
background:
  type: clutter
  colour: [0.55, 0.58, 0.6]
  clutter: {density: 0.6}
motion:
  type: bvh
  file: ../motion/cmu_131_03.bvh
  mapping:
    right: {shoulder: RightShoulder, elbow: RightElbow, wrist: RightWrist}
    left: {shoulder: LeftShoulder, elbow: LeftElbow, wrist: LeftWrist}
    root: Hips
  start_s: 0.0
  speed: 0.6
