# Kinect One (v2) depth camera at 512x424.
name: kinect_one
preset: kinect_one
