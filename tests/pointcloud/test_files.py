import numpy as np
import pytest

from helpers.pointcloud.files import DATA_DIR, ScanSource, format_points, load_points, locate_scan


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
    with pytest.raises(ValueError, match="points"):
        format_points(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="finite"):
        format_points(np.array([[np.nan, 0, 0]]))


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
    bundled = locate_scan("clear_table", data)
    assert bundled == ScanSource("clear_table", (data / "clear_table.txt").resolve(), "bundled", "data/clear_table.txt")
    write(data / "course", "1 2 3\n", "clear_table.txt")
    course = locate_scan("clear_table", data)
    assert (course.origin, course.path) == ("course", (data / "course" / "clear_table.txt").resolve())
    assert str(course) == "Using the course's own scan data/course/clear_table.txt."
    assert str(tmp_path) not in str(bundled) and "data/clear_table.txt" in str(bundled)
    assert "data/course/clear_table.txt" in str(bundled)  # tells the student where the course file goes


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


