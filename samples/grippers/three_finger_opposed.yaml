# A three-finger hand with one finger (the thumb) opposing two, Robotiq-3-Finger-like in
# its basic mode: fingers 1 and 2 side by side, 3 cm apart (a 1 cm gap between their pads), closing parallel toward the
# thumb; each finger closes until it touches. Pads 2 cm wide, 0-4.5 cm from the hand axis
# (parallel faces up to 9 cm apart, comparable to the Robotiq 2F-85's 8.5 cm).
name: three_finger_opposed
kind: three_finger
layout: opposed
spread_deg: 0
finger_spacing_m: 0.03
min_stroke_m: 0.0
max_stroke_m: 0.045
linked: false
finger_width_m: 0.02
finger_thickness_m: 0.01
finger_length_m: 0.06
finger_insertion_m: 0.012
clearance_m: 0.005
palm_thickness_m: 0.03
friction_coefficient: 0.6
pregrasp_backoff_m: 0.10
