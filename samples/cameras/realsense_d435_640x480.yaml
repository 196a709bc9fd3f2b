# Intel RealSense D435, depth aligned to the colour camera at 640x480, millimetre PNGs.
# These are one unit's factory values (the camera of the UnseenObjectClustering demo
# frames); every unit differs by a few pixels: take yours from rs-enumerate-devices -c.
name: realsense_d435_640x480
width: 640
height: 480
fx: 612.937
fy: 613.173
cx: 322.549
cy: 248.158
depth_unit_m: 0.001
# Active stereo. The noise follows the depth imager (f = 384 px at 640x480, 50 mm
# baseline), not the colour camera the depth was aligned to.
sensor: {preset: realsense_d435}
