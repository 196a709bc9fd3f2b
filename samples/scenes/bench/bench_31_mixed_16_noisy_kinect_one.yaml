# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [0.1322840316, -0.481305533, 0.7229096255], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 32, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: cylinder, center: [0.06008844419, -0.3037431217, 0.06354853022], radius: 0.04402799964, height: 0.1270970604, yaw_deg: 0}
  - {type: sphere, center: [-0.4612441213, -0.1062113166, 0.04330364007], radius: 0.04330364007, yaw_deg: 0}
  - {type: sphere, center: [-0.1121899413, 0.1473187355, 0.02391343647], radius: 0.02391343647, yaw_deg: 0}
  - {type: box, center: [0.2785550785, -0.1223093678, 0.04869127886], size: [0.05645043073, 0.04602402223, 0.09738255772], yaw_deg: 80.94670573}
  - {type: sphere, center: [-0.007444805275, -0.2053666651, 0.0262752781], radius: 0.0262752781, yaw_deg: 0}
  - {type: box, center: [0.03170319819, 0.07887200119, 0.05990589374], size: [0.05150500587, 0.06673756821, 0.1198117875], yaw_deg: 81.2172489}
  - {type: sphere, center: [-0.3275478405, -0.3132586891, 0.03981364314], radius: 0.03981364314, yaw_deg: 0}
  - {type: cylinder, center: [-0.07112782402, -0.09396463443, 0.03582912784], radius: 0.04261658788, height: 0.07165825569, yaw_deg: 0}
  - {type: cylinder, center: [0.3975052383, 0.3175476322, 0.04641664047], radius: 0.02952251031, height: 0.09283328093, yaw_deg: 0}
  - {type: box, center: [-0.453824727, 0.1195009125, 0.07303900673], size: [0.06935474048, 0.07002495415, 0.1460780135], yaw_deg: -126.999462}
  - {type: cylinder, center: [0.4166093532, -0.09420139635, 0.05750451431], radius: 0.0351430393, height: 0.1150090286, yaw_deg: 0}
  - {type: box, center: [-0.08843609462, 0.02641928256, 0.05397550999], size: [0.04201300128, 0.07422707292, 0.10795102], yaw_deg: 9.401674082}
  - {type: sphere, center: [-0.4070358323, -0.2063593094, 0.03912456486], radius: 0.03912456486, yaw_deg: 0}
  - {type: sphere, center: [-0.06044945818, -0.2879967601, 0.0258197543], radius: 0.0258197543, yaw_deg: 0}
  - {type: box, center: [0.06915644667, 0.3380869294, 0.03951896623], size: [0.0357256898, 0.04313684734, 0.07903793246], yaw_deg: 103.5772072}
  - {type: cylinder, center: [-0.3958483261, 0.3045451537, 0.07309269365], radius: 0.04377136105, height: 0.1461853873, yaw_deg: 0}
