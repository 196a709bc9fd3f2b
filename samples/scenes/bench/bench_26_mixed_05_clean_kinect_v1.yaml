# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [-0.09981948565, -0.5367544133, 0.6141901428], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 27, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: box, center: [0.1548880856, -0.2062603495, 0.04450708333], size: [0.0728109435, 0.05070660713, 0.08901416666], yaw_deg: -150.2742239}
  - {type: cylinder, center: [0.09411885721, -0.09127055876, 0.05769384175], radius: 0.0255561317, height: 0.1153876835, yaw_deg: 0}
  - {type: cylinder, center: [0.05633762567, 0.1603482164, 0.06066537152], radius: 0.03102865156, height: 0.121330743, yaw_deg: 0}
  - {type: cylinder, center: [-0.2169873615, -0.009416864417, 0.02721929184], radius: 0.03352058442, height: 0.05443858368, yaw_deg: 0}
  - {type: sphere, center: [-0.04968992256, -0.05623416226, 0.04395713975], radius: 0.04395713975, yaw_deg: 0}
