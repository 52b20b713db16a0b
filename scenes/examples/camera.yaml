# Camera of a real video for qmocap-track --camera (docs/tracker.md, "Camera
# file"). Every field below is required; values must be finite.
# Frames: OpenCV's camera frame (+x right, +y down, +z forward); body frame
# of the person: origin between the shoulders, +x their left, +y up, +z out of
# the chest. Pixel centres: the top-left pixel's centre is (0, 0).
width: 640
height: 480
K: [[525.0, 0.0, 319.5],
    [0.0, 525.0, 239.5],
    [0.0, 0.0, 1.0]]
# Where the camera is: 2.4 m in front of the person at shoulder height,
# looking at the chest. (Or give camera_from_world: {rotation: 3x3 rows,
# translation: [x, y, z]} mapping body-frame points into the camera frame.)
look_at:
  eye: [0.0, 0.0, 2.4]
  target: [0.0, -0.15, 0.0]
  up: [0.0, 1.0, 0.0]
# Optional: the lens distortion of a calibrated camera, OpenCV's coefficients
# k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4]]] as cv::calibrateCamera gives them
# (K above is then the calibrated camera matrix). The frames are undistorted
# before tracking.
# distortion: [-0.3, 0.1, 0.001, -0.001, -0.02]
# Without a pose (no look_at or camera_from_world) the camera is placed from
# the init file's joints_px; how it is turned, if known, then helps:
# tilt_deg: 0       # downward tilt of the optical axis (0: level)
# roll_deg: 0       # the image rows' angle from horizontal, + rising right
# tilt_sd_deg: 3    # how sure, degrees
# pan_deg: 0        # where it looks about the vertical: 0 when the person
#                   # faces it, + when it stands to their left
# pan_sd_deg: 5
