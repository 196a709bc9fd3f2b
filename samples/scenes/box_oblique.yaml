# One box on a table seen obliquely by a Kinect v1: top face, front face and both silhouettes.
camera: {preset: kinect_v1}
camera_pose: {position: [0.0, -0.55, 0.75], look_at: [0.0, 0.0, 0.0]}
table: {height_m: 0.0, size_m: [1.2, 0.9]}
objects:
  - {type: box, center: [0.0, 0.0, 0.06], size: [0.06, 0.10, 0.12], yaw_deg: 20}
