# Baxter electric parallel gripper as used in the paper's robot tests: 2–7 cm opening.
name: baxter_parallel
min_opening_m: 0.02
max_opening_m: 0.07
finger_width_m: 0.02
finger_thickness_m: 0.01
finger_length_m: 0.08
finger_insertion_m: 0.015
clearance_m: 0.005
palm_thickness_m: 0.02
friction_coefficient: 0.5
pregrasp_backoff_m: 0.10
