# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [0.03626799034, -0.6302091309, 0.5951808581], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 18, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: sphere, center: [0.04925259937, 0.07999093822, 0.03303566565], radius: 0.03303566565, yaw_deg: 0}
  - {type: sphere, center: [-0.01715713953, -0.1496093031, 0.02486296337], radius: 0.02486296337, yaw_deg: 0}
