# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
camera_pose: {position: [0.207955291, -0.4440400756, 0.769224111], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: true, seed: 22, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: sphere, center: [0.2081968208, -0.1508220105, 0.04313684777], radius: 0.04313684777, yaw_deg: 0}
  - {type: sphere, center: [-0.2796769264, -0.06989637241, 0.02702432806], radius: 0.02702432806, yaw_deg: 0}
  - {type: sphere, center: [0.2975264824, -0.2863350504, 0.02514022491], radius: 0.02514022491, yaw_deg: 0}
  - {type: sphere, center: [-0.2881664743, 0.1693995736, 0.03001508645], radius: 0.03001508645, yaw_deg: 0}
  - {type: sphere, center: [-0.1691667579, 0.06392629515, 0.03211070817], radius: 0.03211070817, yaw_deg: 0}
  - {type: sphere, center: [-0.2223581718, 0.2136852459, 0.0276586449], radius: 0.0276586449, yaw_deg: 0}
  - {type: sphere, center: [-0.161305031, -0.2789218568, 0.02898840431], radius: 0.02898840431, yaw_deg: 0}
  - {type: sphere, center: [-0.157531526, 0.301112433, 0.04176099418], radius: 0.04176099418, yaw_deg: 0}
  - {type: sphere, center: [0.1656748006, 0.2162355012, 0.04416204486], radius: 0.04416204486, yaw_deg: 0}
