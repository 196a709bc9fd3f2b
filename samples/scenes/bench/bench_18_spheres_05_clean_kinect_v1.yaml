# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [-0.1766360273, -0.371941959, 0.7114780361], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 19, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: sphere, center: [0.1920430931, -0.1629212895, 0.02886516414], radius: 0.02886516414, yaw_deg: 0}
  - {type: sphere, center: [-0.01366076406, -0.1237818509, 0.03180871894], radius: 0.03180871894, yaw_deg: 0}
  - {type: sphere, center: [0.1338423089, 0.06877135692, 0.03453680818], radius: 0.03453680818, yaw_deg: 0}
  - {type: sphere, center: [-0.1225146909, -0.104772931, 0.03508079884], radius: 0.03508079884, yaw_deg: 0}
  - {type: sphere, center: [0.1261572118, 0.2000632641, 0.02392719194], radius: 0.02392719194, yaw_deg: 0}
