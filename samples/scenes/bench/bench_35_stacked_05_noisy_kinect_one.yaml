# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [-0.2337179915, -0.4851629732, 0.5339742239], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 36, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: box, center: [0.1695170547, 0.007280027614, 0.05284231325], size: [0.04981224584, 0.05187077588, 0.1056846265], yaw_deg: 131.3426404}
  - {type: box, center: [0.1695170547, 0.007280027614, 0.1509440281], size: [0.04483102125, 0.04668369829, 0.09051880324], yaw_deg: 5.535406359}
  - {type: box, center: [-0.2239620115, -0.1641139366, 0.06583720274], size: [0.08169583579, 0.06045231384, 0.1316744055], yaw_deg: -75.74142239}
  - {type: box, center: [-0.2239620115, -0.1641139366, 0.1979319794], size: [0.06711466892, 0.05440708245, 0.1325151479], yaw_deg: 158.2571329}
  - {type: box, center: [0.06083361645, -0.1586508887, 0.03591669206], size: [0.07074932708, 0.04953856579, 0.07183338411], yaw_deg: -75.89321458}
