# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [0.05345027796, -0.4029527529, 0.6572990153], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 45, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: cylinder, center: [0.07962052295, -0.0230632155, 0.03181209738], radius: 0.02899179881, height: 0.06362419476, yaw_deg: 0}
  - {type: box, center: [0.04141231502, 0.05081901803, 0.0309214932], size: [0.08365692894, 0.06569839108, 0.0618429864], yaw_deg: -130.256309}
  - {type: box, center: [-0.0142399207, -0.04723323258, 0.06371658465], size: [0.08498062547, 0.08059245931, 0.1274331693], yaw_deg: 17.25222146}
  - {type: cylinder, center: [0.03639607324, -0.1383217228, 0.05390650898], radius: 0.04465720172, height: 0.107813018, yaw_deg: 0}
  - {type: box, center: [-0.05624723728, -0.1707848168, 0.04834178253], size: [0.07395450764, 0.07456259264, 0.09668356505], yaw_deg: -132.6222008}
  - {type: cylinder, center: [-0.1278452579, -0.2217019309, 0.07178321949], radius: 0.03434770245, height: 0.143566439, yaw_deg: 0}
  - {type: box, center: [-0.1447421373, -0.2987908508, 0.07290397464], size: [0.05009762976, 0.07130255205, 0.1458079493], yaw_deg: -39.70928922}
  - {type: box, center: [-0.07126681177, -0.339235939, 0.03883661088], size: [0.04136070678, 0.06683801837, 0.07767322177], yaw_deg: -17.50733638}
  - {type: sphere, center: [-0.006826574561, -0.3040839039, 0.03310420721], radius: 0.03310420721, yaw_deg: 0}
