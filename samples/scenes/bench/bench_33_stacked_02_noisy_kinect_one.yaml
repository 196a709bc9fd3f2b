# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [0.2527501754, -0.4962049082, 0.579429476], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 34, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: box, center: [-0.04996763807, 0.08080808257, 0.06882539973], size: [0.06250986824, 0.04876089925, 0.1376507995], yaw_deg: 110.1175891}
  - {type: box, center: [-0.04996763807, 0.08080808257, 0.1731038741], size: [0.05435640338, 0.04388480933, 0.07090614922], yaw_deg: -92.759443}
