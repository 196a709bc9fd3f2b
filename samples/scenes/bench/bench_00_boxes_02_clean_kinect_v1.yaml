# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [-0.1299471183, -0.4284492409, 0.6042571369], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 1, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: box, center: [0.1055241597, -0.09719866174, 0.0430400938], size: [0.03574780343, 0.08174938665, 0.08608018759], yaw_deg: -56.07371642}
  - {type: box, center: [-0.007027279351, 0.04756866468, 0.06586496714], size: [0.08204921695, 0.03972208098, 0.1317299343], yaw_deg: -91.96850891}
