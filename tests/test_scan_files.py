import json
import subprocess
import sys

import numpy as np
import pytest

from helpers import scan_files, scenes
from helpers.io import DATA_DIR, load_points
from helpers.scan_files import ScanFiles, load_truth, truth_json, write_scan


@pytest.fixture(scope="module")
def scans():
    return {name: scenes.simulate(name) for name in scenes.SCENE_NAMES}


def test_cli_writes_the_committed_files_byte_for_byte(tmp_path, capsys):
    assert scan_files.main(["--out", str(tmp_path)]) == 0
    for name in scenes.SCENE_NAMES:
        for suffix in (".txt", ".truth.json"):
            assert (tmp_path / f"{name}{suffix}").read_bytes() == (DATA_DIR / f"{name}{suffix}").read_bytes()
    out = capsys.readouterr().out.splitlines()
    assert out[0] == f"clear_table.txt: {len(load_points(DATA_DIR / 'clear_table.txt'))} points"


def test_python_m_helpers_scenes_still_writes_the_scans(tmp_path):
    """The documented command line (and the names of the old single module) keep working."""
    subprocess.run([sys.executable, "-m", "helpers.scenes", "--out", str(tmp_path), "--scene", "clear_table"],
                   check=True, capture_output=True)
    assert (tmp_path / "clear_table.txt").read_bytes() == (DATA_DIR / "clear_table.txt").read_bytes()
    from helpers.scenes import load_truth as old_name  # the contract: importable from helpers.scenes
    assert old_name is load_truth and scenes.write_scan is write_scan and scenes.truth_json is truth_json
    with pytest.raises(AttributeError, match="nothing"):
        scenes.nothing  # noqa: B018


def test_write_scan_returns_the_two_paths(tmp_path, scans):
    files = write_scan(scans["clear_table"], tmp_path / "new" / "folder")
    assert files == ScanFiles(tmp_path / "new" / "folder" / "clear_table.txt",
                              tmp_path / "new" / "folder" / "clear_table.truth.json")
    np.testing.assert_allclose(load_points(files.points), scans["clear_table"].points, rtol=6e-5, atol=1e-9)
    np.testing.assert_array_equal(load_truth(files.truth).labels, scans["clear_table"].truth.labels)
    with pytest.raises(AttributeError):
        files.points = None  # frozen


def test_write_scan_rejects_bad_input(tmp_path, scans):
    with pytest.raises(ValueError, match="scan"):
        write_scan(scans["clear_table"].points, tmp_path)
    with pytest.raises(ValueError, match="out_dir"):
        write_scan(scans["clear_table"], 3)
    (tmp_path / "a_file").write_text("x")
    with pytest.raises(ValueError, match="out_dir"):
        write_scan(scans["clear_table"], tmp_path / "a_file")


def test_bundled_files_match_their_truth(scans):
    for name, scan in scans.items():
        points = load_points(DATA_DIR / f"{name}.txt")
        truth = load_truth(name)
        assert len(points) == len(truth.labels) == len(scan.points)
        np.testing.assert_allclose(points, scan.points, rtol=6e-5, atol=1e-9)  # 5 significant digits
        np.testing.assert_array_equal(truth.labels, scan.truth.labels)
        doc = json.loads((DATA_DIR / f"{name}.truth.json").read_text())
        assert (doc["scene"], doc["seed"], doc["points"]) == (name, scenes.SEEDS[name], len(points))


def test_truth_file_round_trip_and_errors(tmp_path, scans):
    scan = scans["clear_table"]
    path = tmp_path / "t.truth.json"
    path.write_text(truth_json(scan.truth, scan.scene, scan.seed))
    back = load_truth(path)
    np.testing.assert_array_equal(back.labels, scan.truth.labels)
    np.testing.assert_allclose(back.surfaces[0].normal, scan.truth.surfaces[0].normal, atol=1e-9)
    np.testing.assert_array_equal(load_truth(str(path)).labels, back.labels)  # a str path works too
    with pytest.raises(FileNotFoundError, match="nothing.json"):
        load_truth(tmp_path / "nothing.json")
    with pytest.raises(ValueError, match="name_or_path"):
        load_truth(None)
    doc = json.loads(path.read_text())
    first = doc["surfaces"][0]
    for broken, match in [("{", "not a ground-truth"), (json.dumps({**doc, "labels": [0, 5]}), "labels"),
                          (json.dumps({**doc, "labels": [[0]]}), "labels"),
                          (json.dumps({**doc, "surfaces": [{**first, "normal": None}]}), "unit normal"),
                          (json.dumps({**doc, "surfaces": [{**first, "normal": [1, 1, 0]}]}), "unit normal"),
                          (json.dumps({"labels": []}), "not a ground-truth")]:
        path.write_text(broken)
        with pytest.raises(ValueError, match=match):
            load_truth(path)


def test_truth_json_rounds_to_ten_digits_and_zeroes_residue():
    truth = scenes.Truth(np.array([0, 0]), (scenes.Surface("s", np.array([1e-17, 0.6000000000004, -0.8]), 1.23456789012,
                                                          True, 0.0),))
    doc = json.loads(truth_json(truth, "s", 0))
    assert doc["surfaces"][0]["normal"] == [0.0, 0.6, -0.8]
    assert doc["surfaces"][0]["offset"] == 1.23456789
    for args, match in [((None, "s", 0), "truth"), ((truth, "", 0), "scene_name"), ((truth, "s", -1), "seed"),
                        ((truth, "s", True), "seed")]:
        with pytest.raises(ValueError, match=match):
            truth_json(*args)
