# edgegrasp synthetic benchmark scene (edgegrasp_synth --write-benchmark-set)
camera: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
camera_pose: {position: [0.1233296002, -0.4594443299, 0.7224968959], look_at: [0, 0, 0.04]}
table: {enabled: true, height_m: 0, size_m: [1.2, 0.9]}
noise: {enabled: false, seed: 31, axial_scale: 1, inverse_depth_step: 0.00285, grazing_limit_deg: 80, projector_baseline_m: 0.075, dropout_probability: 0.001}
objects:
  - {type: cylinder, center: [-0.1186091376, 0.2787875751, 0.07291442721], radius: 0.03980282357, height: 0.1458288544, yaw_deg: 0}
  - {type: cylinder, center: [-0.03360901737, 0.07662559838, 0.02520650761], radius: 0.03755614219, height: 0.05041301521, yaw_deg: 0}
  - {type: box, center: [0.2407053411, -0.3462158539, 0.05821275886], size: [0.08597785045, 0.04796977261, 0.1164255177], yaw_deg: -83.45556978}
  - {type: box, center: [-0.2696258388, 0.0619657502, 0.02664434318], size: [0.05704974218, 0.0578209207, 0.05328868637], yaw_deg: 2.133651211}
  - {type: cylinder, center: [0.4267930678, 0.3656439742, 0.05064577211], radius: 0.02363832955, height: 0.1012915442, yaw_deg: 0}
  - {type: cylinder, center: [0.435177436, 0.2954849164, 0.06464381141], radius: 0.02246055024, height: 0.1292876228, yaw_deg: 0}
  - {type: box, center: [0.0837414827, 0.005845581259, 0.03534221171], size: [0.08537799247, 0.06744907823, 0.07068442341], yaw_deg: 5.719746713}
  - {type: sphere, center: [0.04525714202, -0.1964451026, 0.04306415967], radius: 0.04306415967, yaw_deg: 0}
  - {type: box, center: [-0.2807201692, -0.237966031, 0.06284646896], size: [0.05836923278, 0.07872484599, 0.1256929379], yaw_deg: 74.24337081}
  - {type: cylinder, center: [0.08824419419, 0.2436412101, 0.03531577758], radius: 0.0384785897, height: 0.07063155516, yaw_deg: 0}
  - {type: sphere, center: [-0.08037825606, -0.2242681397, 0.03374692317], radius: 0.03374692317, yaw_deg: 0}
  - {type: sphere, center: [0.1014408722, -0.272170693, 0.03114705096], radius: 0.03114705096, yaw_deg: 0}
  - {type: box, center: [-0.1290424265, 0.0321001849, 0.05979827525], size: [0.03930862358, 0.06711450123, 0.1195965505], yaw_deg: -82.32227388}
  - {type: sphere, center: [-0.442558658, -0.3532014962, 0.03992121909], radius: 0.03992121909, yaw_deg: 0}
  - {type: sphere, center: [-0.4563206786, 0.02081620148, 0.03365889259], radius: 0.03365889259, yaw_deg: 0}
  - {type: box, center: [-0.4335924081, -0.1784435561, 0.06596024477], size: [0.04621711361, 0.0882039886, 0.1319204895], yaw_deg: 19.90142532}
