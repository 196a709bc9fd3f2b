# Kinect One (v2) depth camera at 512x424.
name: kinect_one
preset: kinect_one
# Time of flight: noise model and flying-pixel pre-filter (include/edgegrasp/sensor.h).
sensor: {preset: kinect_one}
