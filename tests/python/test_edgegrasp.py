"""The Python module against the programs of the same build: equal grasps on the same
frame, shapes and dtypes, errors with the C++ reason, profiles by name, the GIL."""
import json
import os
import pathlib
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import edgegrasp

BIN = os.environ["EDGEGRASP_BIN"]
SRC = os.environ["EDGEGRASP_SOURCE_DIR"]


@pytest.fixture(scope="module")
def frame(tmp_path_factory, table_mixed_pcd):
    """The README sample scene (conftest.py) and its grasps by edgegrasp_pcd."""
    d = tmp_path_factory.mktemp("frame")
    pcd = table_mixed_pcd
    out = str(d / "grasps.json")
    subprocess.run([os.path.join(BIN, "edgegrasp_pcd"), pcd, "-o", out, "--gripper",
                    os.path.join(SRC, "samples/grippers/robotiq_2f85.yaml"), "--camera",
                    os.path.join(SRC, "samples/cameras/kinect_v1.yaml")],
                   check=True, capture_output=True)
    with open(out) as f:
        ref = json.load(f)
    return pcd, ref


def test_plan_equals_the_pcd_program_on_the_same_frame(frame):
    pcd, ref = frame
    points = edgegrasp.load_pcd(pcd)
    assert points.dtype == np.float32 and points.shape == (480, 640, 3)
    grasps = edgegrasp.plan(points, camera="kinect_v1", gripper="robotiq_2f85")
    assert len(grasps) == len(ref["grasps"]) > 0
    for g, r in zip(grasps, ref["grasps"]):
        assert g["rank"] == r["rank"]
        assert isinstance(g["position"], np.ndarray) and g["position"].dtype == np.float64
        np.testing.assert_array_equal(g["position"], r["position"])
        np.testing.assert_array_equal(g["orientation_xyzw"], r["orientation_xyzw"])
        assert g["width_m"] == r["width_m"] and g["score"] == r["score"]
        np.testing.assert_array_equal(g["robot"]["camera"]["grasp"]["position"],
                                      r["robot"]["camera"]["grasp"]["position"])
        assert [c["edge_type"] for c in g["contacts"]] == [c["edge_type"] for c in r["contacts"]]


def test_any_layout_or_dtype_gives_the_same_grasps(frame):
    pcd, _ = frame
    points = edgegrasp.load_pcd(pcd)
    a = edgegrasp.plan(points, camera="kinect_v1")
    b = edgegrasp.plan(points.astype(np.float64), camera="kinect_v1")  # converted once
    f = np.asfortranarray(points)
    assert not f.flags["C_CONTIGUOUS"]
    c = edgegrasp.plan(f, camera="kinect_v1")
    assert len(a) == len(b) == len(c) > 0
    for x, y, z in zip(a, b, c):
        np.testing.assert_array_equal(x["position"], y["position"])
        np.testing.assert_array_equal(x["position"], z["position"])


def test_full_document_top_and_dict_profiles(frame):
    pcd, ref = frame
    points = edgegrasp.load_pcd(pcd)
    doc = edgegrasp.plan(points, camera={"width": 640, "height": 480, "fx": 525, "fy": 525,
                                         "cx": 319.5, "cy": 239.5},
                         gripper={"name": "robotiq_2f85", "max_opening_m": 0.085,
                                  "min_opening_m": 0.0, "finger_width_m": 0.022},
                         top=2, full=True)
    assert doc["schema"] == "edgegrasp.grasps/1"
    assert len(doc["grasps"]) <= 2 and doc["camera"]["source"] == "profile"
    assert doc["gripper"]["max_opening_m"] == 0.085 and doc["extrinsics"] is None
    assert set(doc["stats"]) == set(ref["stats"])
    names = edgegrasp.profile_names()
    assert "robotiq_2f85" in names["grippers"] and "kinect_v1" in names["cameras"]


def test_extrinsics_give_base_frame_poses(frame):
    pcd, _ = frame
    points = edgegrasp.load_pcd(pcd)
    ext = {"translation_m": [0.5, 0.0, 0.8],
           "rotation_xyzw": [0.7071067811865476, -0.7071067811865476, 0.0, 0.0]}
    g = edgegrasp.plan(points, camera="kinect_v1", extrinsics=ext)[0]
    r = np.array([[0, -1, 0], [-1, 0, 0], [0, 0, -1]], dtype=float)
    cam = g["robot"]["camera"]["grasp"]["position"]
    np.testing.assert_allclose(g["robot"]["base"]["grasp"]["position"],
                               r @ cam + np.array([0.5, 0.0, 0.8]), atol=1e-12)
    assert g["robot"]["base"]["frame"] == "base_link"


def test_label_edges_matches_the_edges_program(frame, tmp_path):
    pcd, _ = frame
    labels = edgegrasp.label_edges(edgegrasp.load_pcd(pcd))
    assert labels.dtype == np.uint32 and labels.shape == (480, 640)
    out = str(tmp_path / "edges.pcd")
    run = subprocess.run([os.path.join(BIN, "edgegrasp_edges"), pcd, "-o", out],
                         check=True, capture_output=True, text=True)
    dd = int(np.count_nonzero(labels & edgegrasp.EDGE_DD))
    concave = int(np.count_nonzero(labels & edgegrasp.EDGE_CD_CONCAVE))
    assert dd > 100 and concave > 0
    # The program reports its per-type pixel counts: the module's must be the same.
    assert f": DD {dd}, " in run.stdout, run.stdout
    assert f", CD concave {concave}, " in run.stdout, run.stdout


def test_open_gaps_off_is_the_programs_no_open_gaps(frame, tmp_path):
    """open_gaps=False in both calls is --no-open-gaps: the sample scene's silhouettes
    against missing depth out to the frame's edge become NaN boundaries."""
    pcd, _ = frame
    points = edgegrasp.load_pcd(pcd)
    on = edgegrasp.label_edges(points)
    off = edgegrasp.label_edges(points, open_gaps=False)
    assert np.count_nonzero(on & edgegrasp.EDGE_OPEN) > 100
    assert np.count_nonzero(off & edgegrasp.EDGE_OPEN) == 0
    run = subprocess.run([os.path.join(BIN, "edgegrasp_edges"), pcd, "-o",
                          str(tmp_path / "e.pcd"), "--no-open-gaps"],
                         check=True, capture_output=True, text=True)
    dd = int(np.count_nonzero(off & edgegrasp.EDGE_DD))
    nan = int(np.count_nonzero(off & edgegrasp.EDGE_NAN_BOUNDARY))
    assert dd < np.count_nonzero(on & edgegrasp.EDGE_DD)
    assert f": DD {dd}, " in run.stdout, run.stdout
    assert f", NaN boundary {nan} px" in run.stdout, run.stdout
    out = str(tmp_path / "g.json")
    subprocess.run([os.path.join(BIN, "edgegrasp_pcd"), pcd, "-o", out,
                    "--no-open-gaps"], check=True, capture_output=True)
    with open(out) as f:
        expected = json.load(f)
    doc = edgegrasp.plan(points, full=True, open_gaps=False)
    assert doc["stats"]["dd_pixels"] == expected["stats"]["dd_pixels"] == dd
    assert edgegrasp.plan(points, full=True)["stats"]["dd_pixels"] > dd


def test_bad_input_raises_with_the_reason():
    with pytest.raises(ValueError, match=r"shape \(H, W, 3\)"):
        edgegrasp.plan(np.zeros((10, 10), dtype=np.float32))
    with pytest.raises(ValueError, match="numpy array"):
        edgegrasp.plan([[1, 2, 3]])
    with pytest.raises(KeyError, match="robotiq_2f85"):  # the message lists the shipped ones
        edgegrasp.plan(np.zeros((8, 8, 3), np.float32), gripper="no_such_gripper")
    with pytest.raises(KeyError, match="kinect_v1"):
        edgegrasp.plan(np.zeros((8, 8, 3), np.float32), sensor="lidar")
    with pytest.raises(ValueError, match="max_opening_m"):
        edgegrasp.plan(np.zeros((8, 8, 3), np.float32), gripper={"max_opening_m": "wide"})
    with pytest.raises(ValueError, match="rotation_xyzw"):
        edgegrasp.plan(np.zeros((8, 8, 3), np.float32),
                       extrinsics={"translation_m": [0, 0, 0], "rotation_xyzw": [0, 0, 0, 2]})
    with pytest.raises(ValueError, match="nowhere.pcd"):
        edgegrasp.load_pcd("/nowhere.pcd")
    # A frame without depth is not an error: no grasp, with the reason.
    doc = edgegrasp.plan(np.full((48, 64, 3), np.nan, np.float32), full=True)
    assert doc["grasps"] == [] and doc["reason"]


def test_the_documents_own_blocks_and_numpy_values_go_back_in(frame):
    pcd, _ = frame
    points = edgegrasp.load_pcd(pathlib.Path(pcd))  # os.PathLike too
    t = np.eye(4)
    t[:3, 3] = [0.5, 0.0, 0.8]
    doc = edgegrasp.plan(points, camera="kinect_v1", gripper="robotiq_2f85", full=True,
                         extrinsics={"translation_m": t[:3, 3],  # numpy values
                                     "rotation_xyzw": np.array([0.0, 0.0, 0.0, 1.0])})
    cam = {k: doc["camera"][k] for k in ("width", "height", "fx", "fy", "cx", "cy")}
    again = edgegrasp.plan(points, camera=cam, gripper=doc["gripper"],
                           extrinsics=doc["extrinsics"], full=True)
    for k, v in doc["gripper"].items():
        np.testing.assert_array_equal(again["gripper"][k], v)
    assert len(again["grasps"]) == len(doc["grasps"]) > 0
    np.testing.assert_array_equal(again["grasps"][0]["robot"]["base"]["grasp"]["position"],
                                  doc["grasps"][0]["robot"]["base"]["grasp"]["position"])


def test_sensor_rules_are_the_programs(frame, tmp_path):
    pcd, _ = frame
    points = edgegrasp.load_pcd(pcd)
    with pytest.raises(ValueError, match="conflicts with the camera profile"):
        edgegrasp.plan(points, camera="realsense_d435_640x480", sensor="kinect_v1")
    with pytest.raises(ValueError, match="preset name"):
        edgegrasp.plan(points, sensor=5)
    # With a camera, as edgegrasp_edges --camera: its sensor block and its focal length.
    a = edgegrasp.label_edges(points, camera="kinect_v1")
    run = subprocess.run([os.path.join(BIN, "edgegrasp_edges"), pcd, "-o",
                          str(tmp_path / "e.pcd"), "--camera",
                          os.path.join(SRC, "samples/cameras/kinect_v1.yaml")],
                         check=True, capture_output=True, text=True)
    concave = int(np.count_nonzero(a & edgegrasp.EDGE_CD_CONCAVE))
    assert f", CD concave {concave}, " in run.stdout, run.stdout
    with pytest.raises(ValueError, match="no such file"):
        edgegrasp.plan(points, gripper="grippers/missing.yaml")


def test_the_gil_is_released_while_planning(frame):
    """With a switch interval far longer than the calls take, a spinning Python thread
    gets the GIL from the main thread only when the main thread releases it: during
    plan() it counts; during a C call that keeps the GIL (sum over a range) it does not.
    One plan() takes a few ms, less than the scheduler may need to wake the spinner on a
    loaded machine, so plan() is called until the spinner has counted, for at most 0.5 s
    (well inside the 1 s after which Python would take the GIL from the main thread)."""
    pcd, _ = frame
    points = edgegrasp.load_pcd(pcd)
    count = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1

    old = sys.getswitchinterval()
    sys.setswitchinterval(1.0)  # before the thread starts: its waits use it too
    t = threading.Thread(target=spin)
    t.start()
    try:
        time.sleep(0.01)  # the spinner runs, then hands the GIL back on our request (<= 1 s)
        before = count[0]
        sum(range(3_000_000))  # ~30 ms in C with the GIL held
        held = count[0] - before
        before = count[0]
        until = time.monotonic() + 0.5
        while count[0] == before and time.monotonic() < until:
            edgegrasp.plan(points, camera="kinect_v1")
        released = count[0] - before
    finally:
        sys.setswitchinterval(old)
        stop.set()
        t.join()
    assert held == 0
    assert released > 0


def test_depth_images_load_like_the_programs_read_them(tmp_path, table_mixed_pcd):
    scene = os.path.join(SRC, "samples/scenes/table_mixed.yaml")
    depth, cam = str(tmp_path / "t-depth.png"), str(tmp_path / "cam.yaml")
    subprocess.run([os.path.join(BIN, "edgegrasp_synth"), scene, "-o", str(tmp_path / "t.pcd"),
                    "--depth-image", depth, "--camera-profile", cam],
                   check=True, capture_output=True)
    points = edgegrasp.load_depth_image(depth, cam)
    ref = edgegrasp.load_pcd(table_mixed_pcd)
    assert points.shape == ref.shape == (480, 640, 3) and points.dtype == np.float32
    valid = np.isfinite(ref[..., 2])
    assert np.array_equal(np.isfinite(points[..., 2]), valid)
    assert np.max(np.abs(points[valid] - ref[valid])) < 0.001  # millimetre depths
    out = str(tmp_path / "g.json")
    subprocess.run([os.path.join(BIN, "edgegrasp_pcd"), depth, "--camera", cam, "-o", out],
                   check=True, capture_output=True)
    with open(out) as f:
        doc = json.load(f)
    grasps = edgegrasp.plan(points, camera=cam)
    assert len(grasps) == len(doc["grasps"]) > 0
    for g, r in zip(grasps, doc["grasps"]):
        np.testing.assert_array_equal(g["position"], r["position"])
    with pytest.raises(ValueError, match="needs a camera"):
        edgegrasp.load_depth_image(depth, None)
    with pytest.raises(ValueError, match="512 x 424"):
        edgegrasp.load_depth_image(depth, "kinect_one")
