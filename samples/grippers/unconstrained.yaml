# No gripper constraint (opening up to 30 cm): the setting of the paper's Table 1 counts.
name: unconstrained
min_opening_m: 0.0
max_opening_m: 0.30
finger_width_m: 0.02
finger_thickness_m: 0.005
finger_length_m: 0.03
finger_insertion_m: 0.005
clearance_m: 0.002
palm_thickness_m: 0.0
friction_coefficient: 0.5
pregrasp_backoff_m: 0.10
