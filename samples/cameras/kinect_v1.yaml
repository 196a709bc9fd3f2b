# Kinect v1 / OpenNI default depth intrinsics at 640x480 (also mOSD's exact model).
name: kinect_v1
width: 640
height: 480
fx: 525.0
fy: 525.0
cx: 319.5
cy: 239.5
# Structured light: its noise model sets the edge thresholds (include/edgegrasp/sensor.h).
sensor: {preset: kinect_v1}
