#!/usr/bin/env bash
# Build libfreenect2 (the Kinect One driver library Debian does not package) from an
# unmodified upstream source tree into a prefix, the way the README tells a Kinect One
# user to: depth decoding on the CPU, no CUDA/OpenCL/OpenGL/VAAPI, no examples.
#   cmake/build-libfreenect2.sh SOURCE_DIR PREFIX
# Needs libusb-1.0-0-dev and libturbojpeg0-dev (cmake/debian-packages-kinect2.txt).
set -euo pipefail
src=$(realpath "$1")
prefix=$(realpath -m "$2") # absolute: it is written into the installed config file
work="$prefix/.build"
rm -rf "$work"
# -DENABLE_CUDA=OFF matters: a CUDA toolkit found on the machine fails the configure.
cmake -S "$src" -B "$work" -DCMAKE_BUILD_TYPE=Release -DBUILD_EXAMPLES=OFF \
  -DBUILD_OPENNI2_DRIVER=OFF -DENABLE_CUDA=OFF -DENABLE_VAAPI=OFF -DENABLE_OPENCL=OFF \
  -DENABLE_OPENGL=OFF -DENABLE_CXX11=ON -DCMAKE_INSTALL_PREFIX="$prefix" >/dev/null
cmake --build "$work" -j2 >/dev/null
cmake --install "$work" >/dev/null
rm -rf "$work"
echo "libfreenect2 installed in $prefix (CMake: -Dfreenect2_DIR=$prefix/lib/cmake/freenect2)"
