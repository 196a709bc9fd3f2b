# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [0.03285784798, -0.5027904167, 0.5613727092], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 16, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: cylinder, center: [0.08314812085, 0.06755380772, 0.07218273375], radius: 0.03717965948, height: 0.1443654675, yaw_deg: 0}
  - {type: cylinder, center: [-0.4179818432, 0.356878486, 0.05104890442], radius: 0.0354644975, height: 0.1020978088, yaw_deg: 0}
  - {type: cylinder, center: [0.1577450499, 0.2310167451, 0.05625761302], radius: 0.04327187225, height: 0.112515226, yaw_deg: 0}
  - {type: cylinder, center: [-0.2759503827, 0.1481341881, 0.02854487565], radius: 0.04446410318, height: 0.0570897513, yaw_deg: 0}
  - {type: cylinder, center: [0.3594155061, 0.2480677734, 0.02662119783], radius: 0.03231825181, height: 0.05324239565, yaw_deg: 0}
  - {type: cylinder, center: [-0.05870185467, -0.237674662, 0.03901060366], radius: 0.03171974743, height: 0.07802120732, yaw_deg: 0}
  - {type: cylinder, center: [0.481536795, -0.05289556046, 0.02989683611], radius: 0.02509913022, height: 0.05979367222, yaw_deg: 0}
  - {type: cylinder, center: [-0.1816252858, -0.3156138408, 0.04582161837], radius: 0.0387753586, height: 0.09164323674, yaw_deg: 0}
  - {type: cylinder, center: [-0.1632937338, -0.0552325948, 0.03079032183], radius: 0.03805863208, height: 0.06158064365, yaw_deg: 0}
  - {type: cylinder, center: [0.2877685682, 0.06643816828, 0.07468745337], radius: 0.04442107391, height: 0.1493749067, yaw_deg: 0}
  - {type: cylinder, center: [-0.3311222257, 0.3736727197, 0.03524515866], radius: 0.03287621368, height: 0.07049031732, yaw_deg: 0}
  - {type: cylinder, center: [-0.4133144858, 0.02520540356, 0.04067590203], radius: 0.0419471439, height: 0.08135180406, yaw_deg: 0}
  - {type: cylinder, center: [-0.2192356034, 0.3587496823, 0.07449303651], radius: 0.04397313619, height: 0.148986073, yaw_deg: 0}
  - {type: cylinder, center: [-0.4100203018, 0.1835739024, 0.02832572357], radius: 0.03905742298, height: 0.05665144714, yaw_deg: 0}
  - {type: cylinder, center: [0.135009547, -0.2192287295, 0.04292088506], radius: 0.02578407047, height: 0.08584177013, yaw_deg: 0}
  - {type: cylinder, center: [0.1101001729, -0.3149182959, 0.05447441975], radius: 0.02903641398, height: 0.1089488395, yaw_deg: 0}
