# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [0.151385156, -0.4631478403, 0.6696194529], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 11, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: cylinder, center: [-0.09853504516, 0.04544751901, 0.03118928101], radius: 0.04314762973, height: 0.06237856201, yaw_deg: 0}
  - {type: cylinder, center: [-0.2099968786, 0.04413450154, 0.05738300936], radius: 0.03636071599, height: 0.1147660187, yaw_deg: 0}
  - {type: cylinder, center: [0.06418622132, -0.1259159058, 0.05645082687], radius: 0.03708352504, height: 0.1129016537, yaw_deg: 0}
  - {type: cylinder, center: [-0.07311113981, -0.08310241012, 0.04512601472], radius: 0.03486651083, height: 0.09025202943, yaw_deg: 0}
  - {type: cylinder, center: [-0.0071607542, 0.1680707944, 0.03390019319], radius: 0.02563260227, height: 0.06780038638, yaw_deg: 0}
