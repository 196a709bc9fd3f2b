# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [-0.108967534, -0.5418111001, 0.7652742602], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 42, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: sphere, center: [-0.0739509325, -0.02861847803, 0.04104491228], radius: 0.04104491228, yaw_deg: 0}
  - {type: cylinder, center: [0.006170761371, -0.04710793694, 0.06049925942], radius: 0.04018249142, height: 0.1209985188, yaw_deg: 0}
