# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [0.1737264787, -0.5409804706, 0.7559777807], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 44, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: sphere, center: [-0.1317395922, 0.1629743453, 0.02333673488], radius: 0.02333673488, yaw_deg: 0}
  - {type: box, center: [-0.1431009279, 0.09544156576, 0.07391460799], size: [0.05034065624, 0.072532501, 0.147829216], yaw_deg: 168.4036948}
  - {type: cylinder, center: [-0.1670276486, 0.02800014121, 0.04251680013], radius: 0.02641494053, height: 0.08503360026, yaw_deg: 0}
  - {type: box, center: [-0.2273319538, 0.02987689858, 0.05026179518], size: [0.05100600832, 0.04162828179, 0.1005235904], yaw_deg: -75.66920167}
  - {type: cylinder, center: [-0.2083069285, -0.04230113314, 0.05063205232], radius: 0.04072472267, height: 0.1012641046, yaw_deg: 0}
