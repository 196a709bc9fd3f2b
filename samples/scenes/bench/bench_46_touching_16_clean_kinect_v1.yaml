# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [-0.1450973461, -0.520710395, 0.6457741248], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 47, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: sphere, center: [0.3165032816, 0.0374950055, 0.04384028635], radius: 0.04384028635, yaw_deg: 0}
  - {type: cylinder, center: [0.2906955857, 0.119233708, 0.05674235857], radius: 0.0408758303, height: 0.1134847171, yaw_deg: 0}
  - {type: sphere, center: [0.2209335615, 0.1450837513, 0.03252151347], radius: 0.03252151347, yaw_deg: 0}
  - {type: cylinder, center: [0.2105176249, 0.07544897346, 0.0732741016], radius: 0.03688796043, height: 0.1465482032, yaw_deg: 0}
  - {type: box, center: [0.1278774386, 0.03919467263, 0.04126745424], size: [0.08817812026, 0.05646913621, 0.08253490849], yaw_deg: 126.6189253}
  - {type: sphere, center: [0.1100394906, -0.03601239929, 0.02393866575], radius: 0.02393866575, yaw_deg: 0}
  - {type: cylinder, center: [0.1583583579, -0.07182132719, 0.06806285079], radius: 0.03520276967, height: 0.1361257016, yaw_deg: 0}
  - {type: cylinder, center: [0.2230114233, -0.06122437074, 0.05635928294], radius: 0.02931298683, height: 0.1127185659, yaw_deg: 0}
  - {type: sphere, center: [0.2412097405, -0.1230069182, 0.03409401524], radius: 0.03409401524, yaw_deg: 0}
  - {type: cylinder, center: [0.3097397501, -0.1433627904, 0.07407756743], radius: 0.03639531094, height: 0.1481551349, yaw_deg: 0}
  - {type: sphere, center: [0.3510652918, -0.2121741037, 0.04287172613], radius: 0.04287172613, yaw_deg: 0}
  - {type: box, center: [0.4260932663, -0.2587011217, 0.04372662832], size: [0.07434374622, 0.04860656147, 0.08745325663], yaw_deg: -26.28468496}
  - {type: box, center: [0.4428679394, -0.3425816958, 0.06769906565], size: [0.05733487231, 0.05616321251, 0.1353981313], yaw_deg: -145.5804334}
  - {type: box, center: [0.360554904, -0.3817291136, 0.04926430778], size: [0.07653270794, 0.0644207552, 0.09852861555], yaw_deg: 28.50969447}
  - {type: cylinder, center: [0.3353358692, -0.3080358616, 0.06649958272], radius: 0.02687077282, height: 0.1329991654, yaw_deg: 0}
  - {type: cylinder, center: [0.2825979433, -0.3248907803, 0.04671830918], radius: 0.02749507502, height: 0.09343661836, yaw_deg: 0}
