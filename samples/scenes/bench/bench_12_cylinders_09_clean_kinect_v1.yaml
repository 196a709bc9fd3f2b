# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [-0.2785537665, -0.5920914021, 0.6459270013], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 13, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: cylinder, center: [-0.04954903348, -0.1578924566, 0.0257278116], radius: 0.04142447999, height: 0.05145562321, yaw_deg: 0}
  - {type: cylinder, center: [0.1991623459, -0.02517527416, 0.07376962093], radius: 0.03013853509, height: 0.1475392419, yaw_deg: 0}
  - {type: cylinder, center: [0.01905723354, 0.2528985015, 0.06560706387], radius: 0.03870546785, height: 0.1312141277, yaw_deg: 0}
  - {type: cylinder, center: [0.1048504029, 0.2513150129, 0.03919656825], radius: 0.02504493767, height: 0.07839313651, yaw_deg: 0}
  - {type: cylinder, center: [0.1498825104, -0.1989012625, 0.06399085519], radius: 0.04002713326, height: 0.1279817104, yaw_deg: 0}
  - {type: cylinder, center: [0.1143470708, -0.3043907941, 0.06220321537], radius: 0.03602837239, height: 0.1244064307, yaw_deg: 0}
  - {type: cylinder, center: [-0.2396989949, -0.1052815406, 0.06137030339], radius: 0.03904273292, height: 0.1227406068, yaw_deg: 0}
  - {type: cylinder, center: [0.1175766612, 0.1487542709, 0.03832634928], radius: 0.03538220912, height: 0.07665269856, yaw_deg: 0}
  - {type: cylinder, center: [-0.08752937463, -0.3095545004, 0.04907843972], radius: 0.02686591367, height: 0.09815687944, yaw_deg: 0}
