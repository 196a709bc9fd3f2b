# A Robotiq 2F-85-like adaptive gripper used as a parallel jaw: 0–8.5 cm stroke, 22 mm pads.
name: robotiq_2f85
min_opening_m: 0.0
max_opening_m: 0.085
finger_width_m: 0.022
finger_thickness_m: 0.009
finger_length_m: 0.045
finger_insertion_m: 0.012
clearance_m: 0.005
palm_thickness_m: 0.03
friction_coefficient: 0.6
pregrasp_backoff_m: 0.10
