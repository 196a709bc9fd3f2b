# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [-0.1335814655, -0.3736166067, 0.651841716], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 26, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: cylinder, center: [-0.05842531021, -0.1223677289, 0.03790441205], radius: 0.03684967821, height: 0.07580882409, yaw_deg: 0}
  - {type: cylinder, center: [0.1263161949, 0.05897290375, 0.02859794013], radius: 0.04129199061, height: 0.05719588026, yaw_deg: 0}
