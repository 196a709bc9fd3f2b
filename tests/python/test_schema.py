"""One result schema (samples/schema/edgegrasp.grasps-1.schema.json) for every output:
edgegrasp_pcd's documents (with and without extrinsics, a workspace box, --top, a frame
without grasps), edgegrasp_live's headless frame lines and chosen grasp, and the Python
module's plan(full=True). The schema is strict, so a renamed or stray key fails."""
import copy
import json
import os
import subprocess

import numpy as np
import pytest

import edgegrasp

jsonschema = pytest.importorskip("jsonschema", reason="python3-jsonschema not installed")

BIN = os.environ["EDGEGRASP_BIN"]
SRC = os.environ["EDGEGRASP_SOURCE_DIR"]
SCHEMA_PATH = os.path.join(SRC, "samples/schema/edgegrasp.grasps-1.schema.json")

EXTRINSICS = """parent_frame: base_link
child_frame: camera_depth_optical_frame
translation_m: [0.5, 0.0, 0.8]
rotation_xyzw: [0.7071068, -0.7071068, 0.0, 0.0]
workspace: {min: [-1.0, -1.0, -0.5], max: [2.0, 1.0, 1.5]}
"""


@pytest.fixture(scope="module")
def validator():
    with open(SCHEMA_PATH) as f:
        schema = json.load(f)
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


@pytest.fixture(scope="module")
def scene(tmp_path_factory, table_mixed_pcd):
    """An output folder, and the README sample scene (conftest.py)."""
    return tmp_path_factory.mktemp("schema"), table_mixed_pcd


def run_pcd(d, pcd, name, *args):
    out = str(d / name)
    subprocess.run([os.path.join(BIN, "edgegrasp_pcd"), pcd, "-o", out, *args],
                   check=True, capture_output=True)
    with open(out) as f:
        return json.load(f)


def errors(validator, doc):
    return [f"{'/'.join(map(str, e.absolute_path))}: {e.message}"
            for e in validator.iter_errors(doc)]


def test_pcd_documents_follow_the_schema(validator, scene):
    d, pcd = scene
    (d / "cam.yaml").write_text(EXTRINSICS)
    docs = [
        run_pcd(d, pcd, "plain.json"),
        run_pcd(d, pcd, "robot.json", "--extrinsics", str(d / "cam.yaml"), "--gripper",
                "robotiq_2f85", "--camera", "kinect_v1", "--top", "2"),
        run_pcd(d, pcd, "sensor.json", "--sensor", "kinect_v1"),
        # Nothing reachable: no grasps, a reason, and the blocks that go null.
        run_pcd(d, pcd, "none.json", "--workspace-depth", "0.1", "0.2"),
        # Three-finger hands: three contacts, fingers, a focus point or null, in the base
        # frame too.
        run_pcd(d, pcd, "three.json", "--gripper", "three_jaw_centric"),
        run_pcd(d, pcd, "three_robot.json", "--gripper", "three_finger_opposed",
                "--extrinsics", str(d / "cam.yaml")),
    ]
    assert docs[0]["grasps"] and docs[1]["extrinsics"] and not docs[3]["grasps"]
    for three in docs[4:]:
        assert three["grasps"] and three["gripper"]["kind"] == "three_finger"
        assert all(len(g["contacts"]) == 3 and len(g["fingers"]) == 3
                   for g in three["grasps"])
    assert all(len(g["robot"]["base"]["finger_closing"]) == 3
               for g in docs[5]["grasps"])
    assert docs[3]["reason"]
    for doc in docs:
        assert errors(validator, doc) == []


def test_live_lines_and_chosen_grasp_follow_the_schema(validator, scene):
    d, pcd = scene
    if not os.path.exists(os.path.join(BIN, "edgegrasp_live")):
        pytest.skip("edgegrasp_live not built (EDGEGRASP_KINECT off)")
    lines = d / "lines.jsonl"
    chosen = d / "chosen.json"
    subprocess.run([os.path.join(BIN, "edgegrasp_live"), "--replay", pcd, "--fps", "5",
                    "--headless", "--lines", str(lines), "-o", str(chosen)],
                   check=True, capture_output=True, timeout=120)
    frames = [json.loads(l) for l in lines.read_text().splitlines()]
    assert "summary" in frames[-1]
    assert len(frames) >= 2
    for doc in frames[:-1]:
        assert errors(validator, doc) == []
    assert errors(validator, json.loads(chosen.read_text())) == []


def to_json(x):
    if isinstance(x, dict):
        return {k: to_json(v) for k, v in x.items()}
    if isinstance(x, list):
        return [to_json(v) for v in x]
    if isinstance(x, np.ndarray):
        return x.tolist()
    return x


def test_python_documents_follow_the_schema(validator, scene):
    _, pcd = scene
    doc = edgegrasp.plan(edgegrasp.load_pcd(pcd), camera="kinect_v1", full=True)
    assert doc["grasps"]
    assert errors(validator, to_json(doc)) == []


def test_the_schema_refuses_what_the_programs_must_not_write(validator, scene):
    d, pcd = scene
    good = run_pcd(d, pcd, "good.json")
    assert good["grasps"]
    bad = []
    doc = copy.deepcopy(good)
    doc["grasp_count"] = 3  # a stray key
    bad.append(doc)
    doc = copy.deepcopy(good)
    doc["grasps"][0]["width"] = doc["grasps"][0].pop("width_m")  # a renamed key
    bad.append(doc)
    doc = copy.deepcopy(good)
    doc["grasps"][0]["contacts"][0]["edge_type"] = "CD_CONCAVE"  # never a contact
    bad.append(doc)
    doc = copy.deepcopy(good)
    doc["stats"]["passes"] = 1
    bad.append(doc)
    doc = copy.deepcopy(good)
    doc["grasps"][0]["robot"]["camera"]["grasp"]["position"] = [0.0, 0.0]
    bad.append(doc)
    doc = copy.deepcopy(good)
    doc["schema"] = "edgegrasp.grasps/2"
    bad.append(doc)
    doc = copy.deepcopy(good)
    doc["grasps"][0]["contacts"][1]["edge_type"] = "NONE"  # on no edge, yet a segment
    bad.append(doc)
    doc = copy.deepcopy(good)
    doc["grasps"][0]["contacts"][1]["segment_id"] = -1  # an edge, yet no segment
    bad.append(doc)
    for doc in bad:
        assert errors(validator, doc), "the schema accepted a bad document"
    # A rim pinch's wall contact: on no edge, segment -1.
    doc = copy.deepcopy(good)
    doc["grasps"][0]["contacts"][1]["edge_type"] = "NONE"
    doc["grasps"][0]["contacts"][1]["segment_id"] = -1
    assert errors(validator, doc) == []
