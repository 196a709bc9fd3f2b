# The TUM RGB-D benchmark's recommended default for its registered depth PNGs (a Kinect
# v1 at 640x480), whose values are 5000 per metre.
name: tum_rgbd_default
width: 640
height: 480
fx: 525.0
fy: 525.0
cx: 319.5
cy: 239.5
depth_unit_m: 0.0002
sensor: {preset: kinect_v1}
