# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [-0.130906079, -0.451419589, 0.7514274913], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 20, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: sphere, center: [-0.1790908903, 0.1689995989, 0.03932926214], radius: 0.03932926214, yaw_deg: 0}
  - {type: sphere, center: [0.06798036098, 0.2079787008, 0.04098345994], radius: 0.04098345994, yaw_deg: 0}
  - {type: sphere, center: [0.1570809282, 0.1544235663, 0.02223632731], radius: 0.02223632731, yaw_deg: 0}
  - {type: sphere, center: [-0.1041063354, -0.02105775816, 0.03107283115], radius: 0.03107283115, yaw_deg: 0}
  - {type: sphere, center: [-0.2043118546, -0.1017875101, 0.02213785703], radius: 0.02213785703, yaw_deg: 0}
