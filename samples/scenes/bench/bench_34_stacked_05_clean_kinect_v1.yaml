# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [-0.03479674388, -0.5395220389, 0.7238010961], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 35, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: box, center: [-0.1205902543, 0.2154768166, 0.06304966886], size: [0.04674501047, 0.03609847307, 0.1260993377], yaw_deg: -149.2560292}
  - {type: box, center: [-0.1205902543, 0.2154768166, 0.183384572], size: [0.04207050942, 0.03248862576, 0.1145704686], yaw_deg: 70.20508639}
  - {type: box, center: [0.07473435607, 0.06678213373, 0.03637558111], size: [0.06369682774, 0.04031124607, 0.07275116223], yaw_deg: -26.09603209}
  - {type: box, center: [0.07473435607, 0.06678213373, 0.1026500319], size: [0.05532995332, 0.03628012146, 0.05979773935], yaw_deg: -148.939124}
  - {type: box, center: [-0.1530357565, 0.0145640905, 0.02510827816], size: [0.08045083793, 0.07982918143, 0.05021655632], yaw_deg: -105.5674824}
