# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [-0.2444696773, -0.4969291009, 0.5503446065], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 3, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: box, center: [0.1828568778, -0.1138202027, 0.07363763671], size: [0.08378979975, 0.05311258797, 0.1472752734], yaw_deg: 10.76078671}
  - {type: box, center: [-0.06366228052, 0.01768789751, 0.07065691765], size: [0.04690074346, 0.05387606293, 0.1413138353], yaw_deg: 74.03859078}
  - {type: box, center: [0.07827746811, 0.1402042747, 0.04601896377], size: [0.05443792391, 0.03683223119, 0.09203792753], yaw_deg: 92.66214495}
  - {type: box, center: [-0.1236963727, -0.2125112661, 0.06916981082], size: [0.08880949799, 0.0753995348, 0.1383396216], yaw_deg: 38.39527867}
  - {type: box, center: [0.08897194056, -0.1983608003, 0.04251830874], size: [0.04403086238, 0.07982703953, 0.08503661748], yaw_deg: 36.84948593}
