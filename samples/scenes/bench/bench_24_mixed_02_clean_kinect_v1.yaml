# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [-0.03591653267, -0.4778267663, 0.6856769509], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 25, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: cylinder, center: [-0.1487648634, -0.1091258637, 0.05495317371], radius: 0.0393205486, height: 0.1099063474, yaw_deg: 0}
  - {type: box, center: [-0.02228504229, -0.05270134545, 0.03275464486], size: [0.07481856578, 0.08564642186, 0.06550928972], yaw_deg: 29.23065533}
