# Five objects of all three kinds, Kinect-like noise: the README's first sample.
camera: {preset: kinect_v1}
camera_pose: {position: [0.0, -0.6, 0.7], look_at: [0.0, 0.05, 0.0]}
noise: {enabled: true, seed: 7}
objects:
  - {type: box, center: [-0.16, 0.02, 0.05], size: [0.06, 0.09, 0.10], yaw_deg: 25}
  - {type: box, center: [0.02, 0.12, 0.04], size: [0.14, 0.05, 0.08], yaw_deg: -10}
  - {type: cylinder, center: [0.15, -0.02, 0.06], radius: 0.035, height: 0.12}
  - {type: sphere, center: [0.0, -0.08, 0.035], radius: 0.035}
  - {type: cylinder, center: [-0.05, 0.0, 0.09], radius: 0.025, height: 0.18}
