# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [-0.1535672384, -0.6345506702, 0.6446167207], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 43, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: box, center: [0.2117668312, -0.121196231, 0.07250465063], size: [0.04332933831, 0.05350288256, 0.1450093013], yaw_deg: 64.29020479}
  - {type: sphere, center: [0.25308065, -0.189753601, 0.04461959935], radius: 0.04461959935, yaw_deg: 0}
  - {type: cylinder, center: [0.1825267757, -0.1922586384, 0.02610175548], radius: 0.02497873202, height: 0.05220351095, yaw_deg: 0}
  - {type: sphere, center: [0.1349761691, -0.2430751902, 0.04361567956], radius: 0.04361567956, yaw_deg: 0}
  - {type: cylinder, center: [0.08001672843, -0.1931031921, 0.03471212859], radius: 0.02966581689, height: 0.06942425717, yaw_deg: 0}
