"""Cost of the Python module over the planner it calls: plan() wall time against the
planner's own timing_ms.total of the same calls (medians). Timing lives here, never in
the tests.

    PYTHONPATH=build/python /usr/bin/python3 tests/benchmarks/bench_python.py FRAME.pcd [N]
"""
import statistics
import sys
import time

import edgegrasp


def main():
    path = sys.argv[1]
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 30
    points = edgegrasp.load_pcd(path)
    edgegrasp.plan(points, camera="kinect_v1")  # warm up
    wall, planner = [], []
    for _ in range(n):
        t = time.perf_counter()
        doc = edgegrasp.plan(points, camera="kinect_v1", full=True)
        wall.append((time.perf_counter() - t) * 1e3)
        planner.append(doc["timing_ms"]["total"])
    over = [w - p for w, p in zip(wall, planner)]
    print(f"{path}: {points.shape[1]}x{points.shape[0]}, {n} calls: plan() "
          f"{statistics.median(wall):.2f} ms, planner {statistics.median(planner):.2f} ms, "
          f"overhead median {statistics.median(over):.3f} ms "
          f"(min {min(over):.3f}, max {max(over):.3f})")


if __name__ == "__main__":
    main()
