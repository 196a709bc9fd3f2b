# One box on a table seen nearly from above: only the top face and its silhouette are visible.
camera: {preset: kinect_v1}
camera_pose: {position: [0.0, -0.02, 0.9], look_at: [0.0, 0.0, 0.0]}
objects:
  - {type: box, center: [0.0, 0.0, 0.05], size: [0.05, 0.09, 0.10], yaw_deg: 0}
