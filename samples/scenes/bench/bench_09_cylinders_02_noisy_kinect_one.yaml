# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [-0.2360051081, -0.5826380992, 0.6956730165], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 10, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: cylinder, center: [0.1174483748, 0.008808080937, 0.06841321707], radius: 0.03847132135, height: 0.1368264341, yaw_deg: 0}
  - {type: cylinder, center: [-0.0825260159, -0.06854040232, 0.05068999848], radius: 0.02514798767, height: 0.101379997, yaw_deg: 0}
