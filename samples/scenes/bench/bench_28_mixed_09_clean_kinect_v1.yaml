# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [-0.1311285534, -0.587446645, 0.5858615505], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 29, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: cylinder, center: [-0.1753867306, -0.09654935627, 0.02514843154], radius: 0.03176510626, height: 0.05029686307, yaw_deg: 0}
  - {type: sphere, center: [0.2438716464, -0.08046106096, 0.0442621734], radius: 0.0442621734, yaw_deg: 0}
  - {type: box, center: [-0.1424271418, -0.2196750937, 0.04806611831], size: [0.08007962697, 0.04927345195, 0.09613223661], yaw_deg: -29.1917383}
  - {type: cylinder, center: [-0.1472428071, 0.2261158461, 0.04908405205], radius: 0.03824201076, height: 0.09816810409, yaw_deg: 0}
  - {type: box, center: [0.1022393531, 0.2163979896, 0.04620682265], size: [0.08339397463, 0.06596996443, 0.0924136453], yaw_deg: 21.57955786}
  - {type: cylinder, center: [0.1574729976, -0.3102851442, 0.06568864658], radius: 0.04369640578, height: 0.1313772932, yaw_deg: 0}
  - {type: sphere, center: [-0.01563077722, -0.1474055158, 0.03857402707], radius: 0.03857402707, yaw_deg: 0}
  - {type: box, center: [0.3077606001, -0.2463369111, 0.06864030113], size: [0.04261142999, 0.04879694403, 0.1372806023], yaw_deg: -179.0518658}
  - {type: box, center: [-0.03769327986, -0.2759125423, 0.02505027446], size: [0.05210029069, 0.08822976856, 0.05010054892], yaw_deg: -14.10149023}
