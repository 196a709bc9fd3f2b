# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [-0.2059698062, -0.5802613113, 0.5991691477], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 15, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: cylinder, center: [0.4280486714, 0.004012348581, 0.06872583029], radius: 0.03779875759, height: 0.1374516606, yaw_deg: 0}
  - {type: cylinder, center: [0.214796406, -0.005324547031, 0.0463788921], radius: 0.02926109969, height: 0.0927577842, yaw_deg: 0}
  - {type: cylinder, center: [0.4948063563, 0.1246843763, 0.07444545798], radius: 0.04113772969, height: 0.148890916, yaw_deg: 0}
  - {type: cylinder, center: [0.3607163517, 0.2467369943, 0.04380095289], radius: 0.0358050485, height: 0.08760190577, yaw_deg: 0}
  - {type: cylinder, center: [-0.2642950002, -0.1554825014, 0.07182897343], radius: 0.03622484138, height: 0.1436579469, yaw_deg: 0}
  - {type: cylinder, center: [0.430435048, -0.1374363993, 0.03399009235], radius: 0.03673123686, height: 0.06798018469, yaw_deg: 0}
  - {type: cylinder, center: [0.3017164191, 0.1135814317, 0.05427693097], radius: 0.03588021478, height: 0.1085538619, yaw_deg: 0}
  - {type: cylinder, center: [0.4608091063, -0.280266783, 0.02649026245], radius: 0.03587748425, height: 0.05298052489, yaw_deg: 0}
  - {type: cylinder, center: [0.1425765495, 0.3666533268, 0.03975045015], radius: 0.0431161205, height: 0.0795009003, yaw_deg: 0}
  - {type: cylinder, center: [0.09477566079, -0.08063112857, 0.04322489363], radius: 0.02865941757, height: 0.08644978726, yaw_deg: 0}
  - {type: cylinder, center: [0.3460457963, -0.1721940793, 0.02795526897], radius: 0.03158951955, height: 0.05591053794, yaw_deg: 0}
  - {type: cylinder, center: [0.0539292837, 0.3209758256, 0.04767002089], radius: 0.03282713446, height: 0.09534004178, yaw_deg: 0}
  - {type: cylinder, center: [-0.07116001312, -0.3812384461, 0.06345840814], radius: 0.02630329815, height: 0.1269168163, yaw_deg: 0}
  - {type: cylinder, center: [0.3341499677, 0.3573991693, 0.06543179934], radius: 0.03725445938, height: 0.1308635987, yaw_deg: 0}
  - {type: cylinder, center: [-0.0474149763, 0.2980546571, 0.04404848242], radius: 0.02692963387, height: 0.08809696484, yaw_deg: 0}
  - {type: cylinder, center: [-0.1836440417, -0.1082506684, 0.06756068134], radius: 0.03705028663, height: 0.1351213627, yaw_deg: 0}
