#!/usr/bin/env bash
# One-step setup on Debian 12: install the packages edgegrasp needs, build it (Release, in
# ./build), then run the main job on a sample the project generates itself:
#   samples/scenes/table_mixed.yaml -> build/sample/table_mixed.pcd (synthetic Kinect frame)
#   -> build/sample/edges.png       (edge map: DD red, CD convex green, concave blue)
#   -> build/sample/grasps.json     (ranked 6D grasps)  + build/sample/grasps.png (overlay)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

# The Debian 12 packages, one a line (shared with .ci/run).
mapfile -t PACKAGES < cmake/debian-packages.txt
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j2

mkdir -p build/sample
./build/apps/edgegrasp_synth samples/scenes/table_mixed.yaml -o build/sample/table_mixed.pcd
./build/apps/edgegrasp_edges build/sample/table_mixed.pcd -o build/sample/edges.pcd \
  --png build/sample/edges.png --ticks
./build/apps/edgegrasp_pcd build/sample/table_mixed.pcd -o build/sample/grasps.json \
  --gripper samples/grippers/baxter_parallel.yaml --camera samples/cameras/kinect_v1.yaml \
  --overlay build/sample/grasps.png
echo "setup: done. Results in build/sample/ (grasps.json, grasps.png, edges.png)"
