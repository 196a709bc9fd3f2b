# An upright cylinder (a can) on a table, oblique view.
camera: {preset: kinect_v1}
camera_pose: {position: [0.0, -0.55, 0.75], look_at: [0.0, 0.0, 0.0]}
objects:
  - {type: cylinder, center: [0.0, 0.0, 0.06], radius: 0.035, height: 0.12}
