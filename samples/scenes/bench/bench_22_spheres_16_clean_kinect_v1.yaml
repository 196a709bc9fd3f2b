# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [0.1653475079, -0.5031247739, 0.7576914928], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 23, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: sphere, center: [0.4080920834, -0.1485618083, 0.02972185569], radius: 0.02972185569, yaw_deg: 0}
  - {type: sphere, center: [0.173949512, -0.2072910181, 0.04018559347], radius: 0.04018559347, yaw_deg: 0}
  - {type: sphere, center: [-0.3185015383, -0.230559267, 0.02842448098], radius: 0.02842448098, yaw_deg: 0}
  - {type: sphere, center: [0.2493357305, 0.3851983096, 0.03443455514], radius: 0.03443455514, yaw_deg: 0}
  - {type: sphere, center: [0.2623345276, 0.2226628169, 0.02873532133], radius: 0.02873532133, yaw_deg: 0}
  - {type: sphere, center: [0.4594474985, 0.2560658844, 0.03003633803], radius: 0.03003633803, yaw_deg: 0}
  - {type: sphere, center: [0.2648295698, -0.1067746092, 0.03952946285], radius: 0.03952946285, yaw_deg: 0}
  - {type: sphere, center: [0.03319829858, 0.002606505445, 0.04101621805], radius: 0.04101621805, yaw_deg: 0}
  - {type: sphere, center: [0.4728019754, -0.3300380298, 0.04098766965], radius: 0.04098766965, yaw_deg: 0}
  - {type: sphere, center: [-0.08799226382, -0.006676315226, 0.03282206546], radius: 0.03282206546, yaw_deg: 0}
  - {type: sphere, center: [-0.1206983554, 0.2443233086, 0.0425623805], radius: 0.0425623805, yaw_deg: 0}
  - {type: sphere, center: [-0.03434278866, -0.3548415123, 0.04368477745], radius: 0.04368477745, yaw_deg: 0}
  - {type: sphere, center: [-0.2304285677, 0.2818842262, 0.02282442394], radius: 0.02282442394, yaw_deg: 0}
  - {type: sphere, center: [-0.207091187, 0.3601975417, 0.03193475663], radius: 0.03193475663, yaw_deg: 0}
  - {type: sphere, center: [-0.4817514309, 0.06390536565, 0.04105332807], radius: 0.04105332807, yaw_deg: 0}
  - {type: sphere, center: [0.02469904042, -0.2656441824, 0.04122080641], radius: 0.04122080641, yaw_deg: 0}
