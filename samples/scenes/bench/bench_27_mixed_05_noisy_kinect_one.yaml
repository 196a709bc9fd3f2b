# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [0.1497594128, -0.3695932038, 0.6633979602], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 28, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: box, center: [0.08693267225, 0.07102591633, 0.07310976887], size: [0.08967768259, 0.06205773564, 0.1462195377], yaw_deg: 3.261774887}
  - {type: sphere, center: [-0.06230548321, -0.03700674018, 0.03586780553], radius: 0.03586780553, yaw_deg: 0}
  - {type: sphere, center: [-0.150126923, -0.1863407031, 0.02449990216], radius: 0.02449990216, yaw_deg: 0}
  - {type: cylinder, center: [0.1945038279, -0.1918368406, 0.04484275145], radius: 0.02696909648, height: 0.0896855029, yaw_deg: 0}
  - {type: sphere, center: [0.05990246061, -0.08156194611, 0.0430642407], radius: 0.0430642407, yaw_deg: 0}
