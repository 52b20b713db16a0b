# Body model for qmocap-track --model: the default adult of
# tracker/model/model.h, written out (every key is optional and defaults to
# these values; tracker/model/model_io.h lists the keys, docs/model.md draws
# the parts). Metres. Measure the person and change the lengths: limb lengths
# or a shoulder width 10 % off triple the tracking error (docs/tracker.md,
# "A body model of the wrong size").
shoulder_half_width: 0.20   # half the distance between the shoulder joint centres
torso: {top: 0.04, length: 0.55, radius0: 0.15, radius1: 0.13, aspect: 0.65}
head: {neck: 0.05, length: 0.23, radius0: 0.075, aspect: 1.25}
arms:                       # both arms; right_arm / left_arm override
  upper_arm: {length: 0.29, radius0: 0.05, radius1: 0.04}   # shoulder to elbow
  forearm: {length: 0.26, radius0: 0.04, radius1: 0.03}     # elbow to wrist
  hand: {length: 0.18, radius0: 0.032, radius1: 0.024, shape: cone}  # wrist to finger tips
