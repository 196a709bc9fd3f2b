# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [0.1584575629, -0.4195892563, 0.7577865024], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 24, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: sphere, center: [0.3076994388, -0.02538620261, 0.03828105093], radius: 0.03828105093, yaw_deg: 0}
  - {type: sphere, center: [0.05211293305, -0.1118597759, 0.02452950415], radius: 0.02452950415, yaw_deg: 0}
  - {type: sphere, center: [-0.106004437, -0.3078845202, 0.04126195267], radius: 0.04126195267, yaw_deg: 0}
  - {type: sphere, center: [0.151913225, 0.1301602927, 0.03625680455], radius: 0.03625680455, yaw_deg: 0}
  - {type: sphere, center: [-0.2200213676, -0.0643866881, 0.02596988724], radius: 0.02596988724, yaw_deg: 0}
  - {type: sphere, center: [0.2232119014, -0.1327132183, 0.03326680428], radius: 0.03326680428, yaw_deg: 0}
  - {type: sphere, center: [0.4556333016, -0.08821151623, 0.04420866821], radius: 0.04420866821, yaw_deg: 0}
  - {type: sphere, center: [-0.3365320661, -0.01439201064, 0.04403429238], radius: 0.04403429238, yaw_deg: 0}
  - {type: sphere, center: [0.4372155497, 0.1448760731, 0.03017849416], radius: 0.03017849416, yaw_deg: 0}
  - {type: sphere, center: [-0.01539729565, -0.1236498476, 0.02271516467], radius: 0.02271516467, yaw_deg: 0}
  - {type: sphere, center: [0.1457956706, 0.3543496201, 0.04427790781], radius: 0.04427790781, yaw_deg: 0}
  - {type: sphere, center: [0.3969258794, 0.3342898004, 0.02893473387], radius: 0.02893473387, yaw_deg: 0}
  - {type: sphere, center: [0.1007535953, -0.3630043243, 0.04224946678], radius: 0.04224946678, yaw_deg: 0}
  - {type: sphere, center: [-0.4203234905, -0.1155302952, 0.03939281592], radius: 0.03939281592, yaw_deg: 0}
  - {type: sphere, center: [0.4912419004, 0.3398471982, 0.03567893013], radius: 0.03567893013, yaw_deg: 0}
  - {type: sphere, center: [-0.166498625, 0.1693100603, 0.04046485158], radius: 0.04046485158, yaw_deg: 0}
