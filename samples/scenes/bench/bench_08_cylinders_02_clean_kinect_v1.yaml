# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [0.1992569385, -0.4577475484, 0.7265364055], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 9, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: cylinder, center: [0.1032531344, 0.08025126039, 0.03914037264], radius: 0.04086279293, height: 0.07828074527, yaw_deg: 0}
  - {type: cylinder, center: [0.0193280701, 0.002562824535, 0.04456051348], radius: 0.03141067393, height: 0.08912102696, yaw_deg: 0}
