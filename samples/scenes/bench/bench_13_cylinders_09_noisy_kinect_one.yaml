# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [-0.1111545192, -0.456253769, 0.7862187298], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 14, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: cylinder, center: [-0.3228688898, 0.1352757672, 0.06451550295], radius: 0.02207436536, height: 0.1290310059, yaw_deg: 0}
  - {type: cylinder, center: [-0.009762696669, 0.0626312432, 0.0391234486], radius: 0.02550471331, height: 0.07824689721, yaw_deg: 0}
  - {type: cylinder, center: [-0.1168514976, -0.09122702223, 0.04509530309], radius: 0.03330942103, height: 0.09019060618, yaw_deg: 0}
  - {type: cylinder, center: [0.03251048722, 0.1594500276, 0.0551890275], radius: 0.03781855023, height: 0.110378055, yaw_deg: 0}
  - {type: cylinder, center: [0.1772309633, -0.2462804322, 0.05280845131], radius: 0.02707069079, height: 0.1056169026, yaw_deg: 0}
  - {type: cylinder, center: [0.2931754003, 0.1362492229, 0.06130694308], radius: 0.02450010006, height: 0.1226138862, yaw_deg: 0}
  - {type: cylinder, center: [0.2704475211, -0.01004138848, 0.03065754317], radius: 0.03089103196, height: 0.06131508634, yaw_deg: 0}
  - {type: cylinder, center: [-0.1627830556, 0.2037340631, 0.02685493647], radius: 0.02258215851, height: 0.05370987293, yaw_deg: 0}
  - {type: cylinder, center: [-0.1635083523, -0.009367635479, 0.06587395706], radius: 0.02943404863, height: 0.1317479141, yaw_deg: 0}
