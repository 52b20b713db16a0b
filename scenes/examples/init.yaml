# Manual initialisation for qmocap-track --init (docs/tracker.md, "Init
# file"): the joint angles of the first frame and, for the reference colour
# histogram of the hands (section IV-B), the image rectangle of a hand in the
# first frame.
#
# pose: radians, or pose_deg: degrees - exactly one of the two, all 8 DOFs.
pose_deg:
  r_shoulder_flex: 0.0
  r_shoulder_abd: 10.0
  r_shoulder_rot: 0.0
  r_elbow_flex: 15.0
  l_shoulder_flex: 0.0
  l_shoulder_abd: 10.0
  l_shoulder_rot: 0.0
  l_elbow_flex: 15.0
# [x, y, width, height] in pixels of the first frame; at least one hand (or
# none, with joints_px marking a wrist or hand tip). A hand
# without a rectangle uses the other hand's histogram.
hand_rect:
  right: [228, 380, 10, 10]
  left: [402, 380, 10, 10]
# With joints_px (below), the pose above is fitted to them within about
# pose_sd_deg (default 10; 0 keeps it as given, for a pose known exactly),
# with the camera when it is placed from them. Optionally fit the model's
# upper arm, forearm and hand lengths (and, with the camera's pose given, the
# shoulder width) too; mark the hand tips then (docs/tracker.md, "Init
# file").
# pose_sd_deg: 10
# fit_lengths: true
# Optional: joint centres in pixels of the first frame, any of {r,l}_shoulder,
# _elbow, _wrist, _hand_tip. With a camera file that gives no pose
# (camera_from_world, look_at) the camera is placed from them (at least 4);
# otherwise they check its pose. These are where camera.yaml sees the pose
# above.
# joints_px:
#   r_shoulder: [275.7, 206.7]
#   r_elbow: [265.0, 268.9]
#   r_wrist: [254.1, 325.4]
#   l_shoulder: [363.3, 206.7]
#   l_elbow: [374.0, 268.9]
#   l_wrist: [384.9, 325.4]
