# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [0.03667666105, -0.5025864785, 0.6917425062], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 21, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: sphere, center: [-0.1226641971, 0.2514225036, 0.04337367792], radius: 0.04337367792, yaw_deg: 0}
  - {type: sphere, center: [0.301085539, -0.09828270989, 0.02975804183], radius: 0.02975804183, yaw_deg: 0}
  - {type: sphere, center: [0.2976136493, 0.2926009466, 0.03146821084], radius: 0.03146821084, yaw_deg: 0}
  - {type: sphere, center: [-0.1360569878, 0.09595209458, 0.04028170774], radius: 0.04028170774, yaw_deg: 0}
  - {type: sphere, center: [-0.2523600736, -0.05670052788, 0.02430836284], radius: 0.02430836284, yaw_deg: 0}
  - {type: sphere, center: [0.08960364486, -0.02349485527, 0.04470506794], radius: 0.04470506794, yaw_deg: 0}
  - {type: sphere, center: [-0.2178677953, -0.1565170045, 0.02452896416], radius: 0.02452896416, yaw_deg: 0}
  - {type: sphere, center: [0.2061405448, -0.1255825173, 0.0416633513], radius: 0.0416633513, yaw_deg: 0}
  - {type: sphere, center: [0.03292004736, -0.1908096153, 0.02724732826], radius: 0.02724732826, yaw_deg: 0}
