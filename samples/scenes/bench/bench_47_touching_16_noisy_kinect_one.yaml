# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [0.07935245493, -0.436281409, 0.7248211812], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 48, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: cylinder, center: [0.3122679849, -0.1803413767, 0.0748563912], radius: 0.03947420406, height: 0.1497127824, yaw_deg: 0}
  - {type: box, center: [0.376844918, -0.2178689282, 0.04112271772], size: [0.04544462283, 0.05116139336, 0.08224543544], yaw_deg: -110.8090485}
  - {type: cylinder, center: [0.3373721435, -0.2761069243, 0.02653354106], radius: 0.03513942481, height: 0.05306708212, yaw_deg: 0}
  - {type: sphere, center: [0.3577196158, -0.3518753056, 0.04231353715], radius: 0.04231353715, yaw_deg: 0}
  - {type: box, center: [0.4197909329, -0.2971186812, 0.02850067252], size: [0.03740887071, 0.06948617515, 0.05700134504], yaw_deg: 95.95058362}
  - {type: sphere, center: [0.494473349, -0.3009305207, 0.03432157807], radius: 0.03432157807, yaw_deg: 0}
  - {type: box, center: [0.4852268946, -0.3795243868, 0.04406737879], size: [0.05427115219, 0.06879989681, 0.08813475757], yaw_deg: -14.45687046}
  - {type: cylinder, center: [0.4163114509, -0.3889685424, 0.03100624946], radius: 0.0247452113, height: 0.06201249892, yaw_deg: 0}
