# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [-0.2324187404, -0.5511588185, 0.5692551632], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 30, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: sphere, center: [0.2861092273, -0.2143710321, 0.02478564311], radius: 0.02478564311, yaw_deg: 0}
  - {type: sphere, center: [0.1985003427, -0.01113944744, 0.02291942727], radius: 0.02291942727, yaw_deg: 0}
  - {type: cylinder, center: [-0.2727860162, 0.1040295994, 0.02939496046], radius: 0.02830578623, height: 0.05878992091, yaw_deg: 0}
  - {type: sphere, center: [-0.2276096417, -0.2086976565, 0.03734109121], radius: 0.03734109121, yaw_deg: 0}
  - {type: sphere, center: [0.04409506943, -0.09210581807, 0.04203846517], radius: 0.04203846517, yaw_deg: 0}
  - {type: cylinder, center: [-0.03435426895, 0.01185909388, 0.05863076292], radius: 0.02963821637, height: 0.1172615258, yaw_deg: 0}
  - {type: sphere, center: [4.099246453e-06, 0.2661883667, 0.02898772729], radius: 0.02898772729, yaw_deg: 0}
  - {type: cylinder, center: [0.3238759681, 0.2594532774, 0.05352630896], radius: 0.0287000203, height: 0.1070526179, yaw_deg: 0}
  - {type: sphere, center: [-0.1737200777, 0.131436234, 0.04325504306], radius: 0.04325504306, yaw_deg: 0}
