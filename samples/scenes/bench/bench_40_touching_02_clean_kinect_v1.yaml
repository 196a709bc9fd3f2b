# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [0.1482117892, -0.5438931171, 0.5901095969], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 41, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: sphere, center: [0.09459841826, -0.04598000037, 0.03997295764], radius: 0.03997295764, yaw_deg: 0}
  - {type: sphere, center: [0.02061874167, -0.05527423235, 0.03358826081], radius: 0.03358826081, yaw_deg: 0}
