# A three-finger hand with one finger (the thumb) opposing two, Barrett-BH8-like: fingers
# 1 and 2 spread 25 deg to either side of the thumb's opposite, every line of action
# through the hand axis, each finger closing until it touches. Pads 2 cm wide, 0.5-6 cm
# from the hand axis; fingers 1 and 2 clear each other from about 2.4 cm of stroke.
name: three_finger_spread
kind: three_finger
layout: opposed
spread_deg: 50
finger_spacing_m: 0.0
min_stroke_m: 0.005
max_stroke_m: 0.06
linked: false
finger_width_m: 0.02
finger_thickness_m: 0.01
finger_length_m: 0.07
finger_insertion_m: 0.012
clearance_m: 0.005
palm_thickness_m: 0.03
friction_coefficient: 0.6
pregrasp_backoff_m: 0.10
