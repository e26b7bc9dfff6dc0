"""Tests for helpers.pointcloud.files: the course's point-cloud format, locating scans, the bundled scans'
files and ground truth."""

import json
import subprocess
import sys

import numpy as np
import pytest
from rejections import each_rejection, rejects

from helpers.pointcloud import files, scenes
from helpers.pointcloud.files import (
    DATA_DIR,
    ScanSource,
    data_folder,
    format_points,
    load_points,
    load_truth,
    locate_scan,
    truth_json,
    write_scan,
)


def write(tmp_path, text, name="scan.txt", mode="w"):
    path = tmp_path / name
    if mode == "wb":
        path.write_bytes(text)
    else:
        path.write_text(text)
    return path


def test_reads_the_course_format(tmp_path):
    path = write(tmp_path, "0.1 -0.2 1.5\n\n1e-3 2 3\n-0.5 0.25 2.75\n")  # blank lines are allowed
    points = load_points(path)
    assert points.dtype == np.float64 and points.shape == (3, 3)
    np.testing.assert_array_equal(points, [[0.1, -0.2, 1.5], [0.001, 2, 3], [-0.5, 0.25, 2.75]])
    assert load_points(str(path)).shape == (3, 3)


def test_format_points_is_five_significant_digits_single_spaces():
    text = format_points(np.array([[0.123456789, -1.0, 2.5], [1234567.0, 1e-7, 0.0]]))
    assert text == "0.12346 -1 2.5\n1.2346e+06 1e-07 0\n"


def test_round_trip_to_five_digits(tmp_path):
    rng = np.random.default_rng(0)
    p = rng.normal(size=(500, 3))
    back = load_points(write(tmp_path, format_points(p)))
    np.testing.assert_allclose(back, p, rtol=5e-5, atol=1e-12)


def test_a_bundled_scan_reads_like_numpys_own_parser():
    # (speed is measured by the benchmarks, not here: a wall-clock bound is flaky on a loaded machine)
    path = DATA_DIR / "clean_hallway.txt"
    points = load_points(path)
    assert points.shape[0] > 16000
    np.testing.assert_array_equal(points, np.loadtxt(path))


def test_locate_scan_prefers_the_course_file(tmp_path):
    data = tmp_path / "data"
    (data / "course").mkdir(parents=True)
    write(data, "1 2 3\n", "clear_table.txt")
    bundled = locate_scan("clear_table", data)  # a folder of the student's own
    assert bundled == ScanSource("clear_table", (data / "clear_table.txt").resolve(), "own", "data/clear_table.txt")
    write(data / "course", "1 2 3\n", "clear_table.txt")
    course = locate_scan("clear_table", data)
    assert (course.origin, course.path) == ("course", (data / "course" / "clear_table.txt").resolve())
    assert str(course) == "Using the course's own scan data/course/clear_table.txt."
    assert str(bundled) == "Using your own scan data/clear_table.txt."  # not called the bundled simulated scan
    shipped = locate_scan("clear_table", DATA_DIR)
    assert shipped.origin == "bundled" and str(shipped).startswith("Using the bundled simulated scan data/clear_table")
    assert "data/course/clear_table.txt" in str(shipped)  # tells the student where the course file goes


def test_locate_scan_default_folder_finds_the_bundled_scans():
    for name in ("clear_table", "cluttered_table", "clean_hallway", "cluttered_hallway"):
        source = locate_scan(name)
        assert source.path.is_file() and source.origin in ("course", "bundled")
        assert source.shown.startswith("data/")


def test_locate_scan_shows_the_resolved_folder(tmp_path):
    data = tmp_path / "data"
    (data / "sub").mkdir(parents=True)
    write(data, "1 2 3\n", "clear_table.txt")
    source = locate_scan("clear_table", str(data / "sub" / ".."))
    assert source.shown == "data/clear_table.txt" and source.path == (data / "clear_table.txt").resolve()
    assert ".." not in str(source)


# ---------------------------------------------------------------- real-world files (issue 14)

def test_a_utf8_byte_order_mark_is_accepted(tmp_path):
    path = write(tmp_path, "\ufeff1 2 3\n4 5 6\n7 8 9\n".encode("utf-8"), mode="wb")  # a Windows editor's file
    np.testing.assert_array_equal(load_points(path), [[1, 2, 3], [4, 5, 6], [7, 8, 9]])


def test_line_numbers_count_newlines_only(tmp_path):
    """A form feed or U+2028 inside a line is white space to numpy, not a line break: the bad line is line 3."""
    for separator in ("\f", "\u2028", "\x0b"):
        path = write(tmp_path, f"1 2 3\n4 5{separator}6\n7 8 x\n".encode(), mode="wb")
        with pytest.raises(ValueError, match=r"scan.txt, line 3: could not convert string 'x'"):
            load_points(path)


@pytest.mark.parametrize("content, start", [
    ("1 2 3\n4 5 6\n", ": only 2 point(s); a plane needs at least 3"),
    ("1 2 3\n4 5\n7 8 9\n", ", line 2: need 3 numbers (x y z) a line, found 2"),
    ("1 2\n3 4\n5 6\n", ", line 1: need 3 numbers (x y z) a line, found 2"),
    ("# x y\n1 2\n3 4 5\n", ", line 2: need 3 numbers (x y z) a line, found 2"),  # the first row is wrong
    ("1 2 3\r\n4 5 6\r\n7 8 inf\r\n", ", line 3: a coordinate is not finite"),
    (b"1 2 3\n\xff\xfe 5 6\n", ": not a UTF-8 text file"),
    ("1 2 3\n\n# a comment\n4 5 6\n1_000 2 3\n", ", line 5: could not convert string '1_000'"),  # issue 21
])
def test_load_points_refuses(tmp_path, content, start):
    path = write(tmp_path, content, mode="wb" if isinstance(content, bytes) else "w")
    rejects(lambda: load_points(path), ValueError, f"{path}{start}")


# ---------------------------------------------------------------- the bundled scans' files

@pytest.fixture(scope="module")
def scans():
    return {name: scenes.simulate(name) for name in scenes.SCENE_NAMES}


def test_cli_writes_the_committed_files_byte_for_byte(tmp_path, capsys):
    assert files.main(["--out", str(tmp_path)]) == 0
    for name in scenes.SCENE_NAMES:
        for suffix in (".txt", ".truth.json"):
            assert (tmp_path / f"{name}{suffix}").read_bytes() == (DATA_DIR / f"{name}{suffix}").read_bytes()
    out = capsys.readouterr().out.splitlines()
    assert out[0] == f"clear_table.txt: {len(load_points(DATA_DIR / 'clear_table.txt'))} points"
    assert not list(tmp_path.glob(".*.tmp"))  # the atomic writes leave no temporary files


def test_python_m_helpers_pointcloud_writes_the_scans_keeping_modes(tmp_path):
    """The command line the README documents; a file it replaces keeps its mode (issue 21)."""
    (tmp_path / "clear_table.txt").write_text("old")
    (tmp_path / "clear_table.txt").chmod(0o604)
    subprocess.run([sys.executable, "-m", "helpers.pointcloud", "--out", str(tmp_path), "--scene", "clear_table"],
                   check=True, capture_output=True)
    assert (tmp_path / "clear_table.txt").read_bytes() == (DATA_DIR / "clear_table.txt").read_bytes()
    assert (tmp_path / "clear_table.txt").stat().st_mode & 0o777 == 0o604


def test_write_scan_returns_the_two_paths(tmp_path, scans):
    points, truth = write_scan(scans["clear_table"], tmp_path / "new" / "folder")
    assert (points, truth) == (tmp_path / "new" / "folder" / "clear_table.txt",
                               tmp_path / "new" / "folder" / "clear_table.truth.json")
    np.testing.assert_allclose(load_points(points), scans["clear_table"].points, rtol=6e-5, atol=1e-9)
    np.testing.assert_array_equal(load_truth(truth).labels, scans["clear_table"].truth.labels)


def test_bundled_files_match_their_truth(scans):
    for name, scan in scans.items():
        points = load_points(DATA_DIR / f"{name}.txt")
        truth = load_truth(name)
        assert len(points) == len(truth.labels) == len(scan.points)
        np.testing.assert_allclose(points, scan.points, rtol=6e-5, atol=1e-9)  # 5 significant digits
        np.testing.assert_array_equal(truth.labels, scan.truth.labels)
        doc = json.loads((DATA_DIR / f"{name}.truth.json").read_text())
        assert (doc["scene"], doc["seed"], doc["points"]) == (name, scenes.SEEDS[name], len(points))


def test_truth_file_round_trip(tmp_path, scans):
    scan = scans["clear_table"]
    path = tmp_path / "t.truth.json"
    path.write_text(truth_json(scan.truth, scan.scene, scan.seed))
    back = load_truth(path)
    np.testing.assert_array_equal(back.labels, scan.truth.labels)
    np.testing.assert_allclose(back.surfaces[0].normal, scan.truth.surfaces[0].normal, atol=1e-9)
    np.testing.assert_array_equal(load_truth(str(path)).labels, back.labels)  # a str path works too


def test_truth_json_rounds_to_ten_digits_and_zeroes_residue():
    truth = scenes.Truth(np.array([0, 0]), (scenes.Surface("s", np.array([1e-17, 0.6000000000004, -0.8]), 1.23456789012,
                                                          True, 0.0),))
    doc = json.loads(truth_json(truth, "s", 0))
    assert doc["surfaces"][0]["normal"] == [0.0, 0.6, -0.8]
    assert doc["surfaces"][0]["offset"] == 1.23456789


def test_load_truth_refuses(tmp_path, scans):
    scan = scans["clear_table"]
    doc = json.loads(truth_json(scan.truth, scan.scene, scan.seed))
    first = doc["surfaces"][0]
    path = tmp_path / "t.truth.json"
    with pytest.raises(FileNotFoundError, match="nothing.json"):
        load_truth(tmp_path / "nothing.json")
    for broken, match in [("{", "not a ground-truth"), (json.dumps({**doc, "labels": [0, 5]}), "labels"),
                          (json.dumps({**doc, "surfaces": [{**first, "normal": [1, 1, 0]}]}), "unit normal"),
                          (json.dumps({"labels": []}), "not a ground-truth")]:
        path.write_text(broken)
        with pytest.raises(ValueError, match=match):
            load_truth(path)


def test_a_bad_line_late_in_a_large_file_is_found_by_its_row(tmp_path):
    """Issue 21: numpy names the bad data row; the file is read up to it (the slow full check once took 8 s
    for a million lines).  Blank and comment lines are counted as lines, not rows."""
    text = "# header\n" + "1 2 3\n\n" * 20_000 + "4 5 six\n"
    with pytest.raises(ValueError, match=r"scan.txt, line 40002: could not convert string 'six'"):
        load_points(write(tmp_path, text))
    with pytest.raises(ValueError, match=r"scan.txt, line 40002: a coordinate is not finite"):
        load_points(write(tmp_path, text.replace("six", "nan")))


def test_empty_names_and_devices():
    """Issue 21: '' was "'.': is a directory", /dev/null "no such point-cloud file"."""
    with pytest.raises(ValueError, match="path: need a file name, got ''"):
        load_points("")
    with pytest.raises(ValueError, match="/dev/null: empty file, no points"):
        load_points("/dev/null")


def test_the_command_line_refuses_bad_folders_before_writing(tmp_path, monkeypatch, capsys):
    """Issue 21: --out naming a file (was a FileExistsError traceback), --out '' (wrote into the current
    folder), a folder that cannot be written (a PermissionError naming the temporary file)."""
    (tmp_path / "a_file").write_text("")
    monkeypatch.chdir(tmp_path)
    cases = [(str(tmp_path / "a_file"), "is a file, not a folder"), ("", "need a folder name"),
             (str(tmp_path / "a_file" / "sub"), "a_file is a file, not a folder")]
    for out, message in cases:
        with pytest.raises(SystemExit) as stop:
            files.main(["--out", out, "--scene", "clear_table"])
        assert stop.value.code == 2 and message in capsys.readouterr().err, out
    monkeypatch.setattr(files.os, "access", lambda path, mode: False)  # read-only, in process so that root sees it
    with pytest.raises(SystemExit) as stop:
        files.main(["--out", str(tmp_path / "new"), "--scene", "clear_table"])
    assert stop.value.code == 2 and f"cannot write in {tmp_path} (permission denied)" in capsys.readouterr().err
    assert [p.name for p in tmp_path.iterdir()] == ["a_file"]  # nothing was written


def test_the_data_folder_is_found_beside_the_package_or_named(tmp_path, monkeypatch):
    """A package installed without data/ (not editable) finds it from a notebook's folder, or says where it
    looked."""
    assert data_folder() == DATA_DIR
    monkeypatch.setattr(files, "DATA_DIR", tmp_path / "site-packages" / "data")
    (tmp_path / "repo" / "notebooks").mkdir(parents=True)
    monkeypatch.chdir(tmp_path / "repo" / "notebooks")
    with pytest.raises(FileNotFoundError, match="looked in .*site-packages/data and in data/ of .*notebooks"):
        data_folder()
    (tmp_path / "repo" / "data").mkdir()
    (tmp_path / "repo" / "data" / "clear_table.txt").write_text("1 2 3\n")
    assert data_folder() == tmp_path / "repo" / "data"


REJECTED = {
    "a scan name with a path": (lambda: locate_scan("../etc/passwd"), ValueError,
                                "name: need a plain scan name such as 'clear_table', got '../etc/passwd'"),
    "no such scan": (lambda: locate_scan("no_such_scan", DATA_DIR), FileNotFoundError,
                     "name: no scan 'no_such_scan': neither data/course/no_such_scan.txt nor data/no_such_scan.txt"),
}


@each_rejection(REJECTED)
def test_rejections(call, error, start):
    rejects(call, error, start)
