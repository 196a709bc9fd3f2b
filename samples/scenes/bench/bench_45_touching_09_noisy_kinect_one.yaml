# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [-0.04263352347, -0.4885116986, 0.5902822418], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 46, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: sphere, center: [-0.3221990875, -0.1174169666, 0.04292291389], radius: 0.04292291389, yaw_deg: 0}
  - {type: cylinder, center: [-0.2571032626, -0.0883421893, 0.06875795174], radius: 0.02737090834, height: 0.1375159035, yaw_deg: 0}
  - {type: box, center: [-0.1924114829, -0.0524742805, 0.0326401084], size: [0.05791364831, 0.0704489162, 0.0652802168], yaw_deg: 158.1781634}
  - {type: box, center: [-0.2417345718, 0.004630375157, 0.04867819162], size: [0.04369409577, 0.03770819648, 0.09735638323], yaw_deg: 9.708647834}
  - {type: cylinder, center: [-0.2036252917, 0.04165157217, 0.04969900953], radius: 0.02327307732, height: 0.09939801906, yaw_deg: 0}
  - {type: box, center: [-0.2185397875, 0.1092909204, 0.06007261635], size: [0.06512951943, 0.06208812389, 0.1201452327], yaw_deg: -14.22736744}
  - {type: box, center: [-0.2447929147, 0.201806785, 0.0256113342], size: [0.06554396431, 0.07599439492, 0.0512226684], yaw_deg: -9.80487911}
  - {type: cylinder, center: [-0.298727674, 0.2523037939, 0.0473259221], radius: 0.02270682786, height: 0.0946518442, yaw_deg: 0}
  - {type: box, center: [-0.2893019187, 0.3196345779, 0.07434652771], size: [0.07942399542, 0.03917762664, 0.1486930554], yaw_deg: -33.21957953}
