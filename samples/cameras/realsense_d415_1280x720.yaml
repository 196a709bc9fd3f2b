# Intel RealSense D415 depth at 1280x720, millimetre PNGs. Nominal intrinsics from the
# datasheet's 65° x 40° depth field of view (fx = 640 / tan 32.5°, fy = 360 / tan 20°);
# every unit differs by a few pixels: take yours from rs-enumerate-devices -c.
name: realsense_d415_1280x720
width: 1280
height: 720
fx: 1004.6
fy: 989.1
cx: 639.5
cy: 359.5
depth_unit_m: 0.001
# Active stereo, 55 mm baseline, f = 1000 px: 1.5 mm noise at 1 m.
sensor: {preset: realsense_d415}
