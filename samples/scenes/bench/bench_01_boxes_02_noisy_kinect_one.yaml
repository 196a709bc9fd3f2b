# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [-0.05826840854, -0.4813284322, 0.630719079], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 2, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: box, center: [0.01498027576, 0.03921512551, 0.0470017192], size: [0.08043338739, 0.0588910943, 0.0940034384], yaw_deg: -91.92349755}
  - {type: box, center: [0.02066112204, -0.08402750881, 0.05325392572], size: [0.08262987734, 0.04200421035, 0.1065078514], yaw_deg: 61.75471225}
