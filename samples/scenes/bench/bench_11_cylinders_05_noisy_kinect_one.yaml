# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [-0.2032699812, -0.5972713485, 0.6288486482], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 12, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: cylinder, center: [-0.1326909811, -0.2087990121, 0.049697871], radius: 0.03971407272, height: 0.09939574199, yaw_deg: 0}
  - {type: cylinder, center: [-0.03827419424, 0.02209145157, 0.07283838332], radius: 0.02287298698, height: 0.1456767666, yaw_deg: 0}
  - {type: cylinder, center: [-0.04702349022, 0.09944383849, 0.05602015041], radius: 0.0265165231, height: 0.1120403008, yaw_deg: 0}
  - {type: cylinder, center: [0.2168421107, 0.1609246332, 0.07484512703], radius: 0.02694059242, height: 0.1496902541, yaw_deg: 0}
  - {type: cylinder, center: [-0.159020348, 0.0701769405, 0.06409021981], radius: 0.04125289043, height: 0.1281804396, yaw_deg: 0}
