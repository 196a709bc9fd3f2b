# A centric three-jaw gripper: jaws at 0, 120 and 240 deg about the hand axis, moving
# together (one stroke for all three), 1.5 cm wide pads, 0.5-4.25 cm from the axis (round
# parts up to 8.5 cm across, the Robotiq 2F-85's stroke).
name: three_jaw_centric
kind: three_finger
layout: centric
min_stroke_m: 0.005
max_stroke_m: 0.0425
linked: true
# Each jaw's push at least 3 deg inside its contact's friction cone: linked jaws cannot
# load one jaw more than another (simulated, rank 1: 62 % held without the margin, 87 %
# with it).
friction_margin_deg: 3
finger_width_m: 0.015
finger_thickness_m: 0.01
finger_length_m: 0.05
finger_insertion_m: 0.012
clearance_m: 0.004
palm_thickness_m: 0.03
friction_coefficient: 0.6
pregrasp_backoff_m: 0.10
