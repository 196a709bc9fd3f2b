# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [0.1133305847, -0.4515457749, 0.5970668501], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 33, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: box, center: [0.04523986298, 0.028340953, 0.04101178917], size: [0.0497759812, 0.08265981458, 0.08202357834], yaw_deg: -80.54757191}
  - {type: box, center: [0.04523986298, 0.028340953, 0.1450924597], size: [0.04479838308, 0.06133213827, 0.1261377628], yaw_deg: 106.5023121}
