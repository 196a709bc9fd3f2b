# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [0.05818675286, -0.4724330505, 0.6542441771], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 17, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: sphere, center: [-0.05047213766, 0.1125607445, 0.0355902234], radius: 0.0355902234, yaw_deg: 0}
  - {type: sphere, center: [0.07958487417, -0.1376773743, 0.02719136358], radius: 0.02719136358, yaw_deg: 0}
