# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [-0.2181631286, -0.4040018239, 0.6554912743], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 4, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: box, center: [0.1536952597, 0.07790996808, 0.07457480203], size: [0.03655595062, 0.05333717008, 0.1491496041], yaw_deg: -56.87506526}
  - {type: box, center: [0.02041920066, -0.1753398407, 0.05001097595], size: [0.08487644362, 0.06540173982, 0.1000219519], yaw_deg: 162.1941136}
  - {type: box, center: [-0.1298949544, -0.06256560266, 0.04211363157], size: [0.05972991518, 0.06123860865, 0.08422726315], yaw_deg: -163.7188834}
  - {type: box, center: [0.05788249343, 0.05313367498, 0.07050018404], size: [0.05862079363, 0.06892042078, 0.1410003681], yaw_deg: 23.23533996}
  - {type: box, center: [0.204148569, 0.2030230874, 0.06481611634], size: [0.06344353531, 0.03574887019, 0.1296322327], yaw_deg: 93.17230891}
