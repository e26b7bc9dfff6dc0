"""Reading a samples file, the sample grid and the checks on (x, y): against numpy.loadtxt and hand-written files."""

from pathlib import Path

import numpy as np
import pytest

from helpers.pointcloud import load_points
from helpers.samples import PROBLEM2_FILE, load_samples, sample_points


def test_the_bundled_file_is_found_from_any_working_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # as nbconvert runs a copied notebook: in its own folder, away from the repository
    assert PROBLEM2_FILE == Path(__file__).resolve().parents[1] / "data" / "problem2.txt"
    assert load_samples(PROBLEM2_FILE).size == 101


def test_loader_errors_name_file_and_line(tmp_path):
    good = tmp_path / "good.txt"
    good.write_text("1 2.5e0\n\n  -3\n")
    np.testing.assert_array_equal(load_samples(good), [1, 2.5, -3])
    bad = tmp_path / "bad.txt"
    bad.write_text("1 2\n3 x4 5\n")
    with pytest.raises(ValueError, match=r"bad\.txt, line 2: 'x4' is not a number"):
        load_samples(bad)
    nan = tmp_path / "nan.txt"
    nan.write_text("1\n2\nnan\n")
    with pytest.raises(ValueError, match=r"nan\.txt, line 3: 'nan' is not a finite number"):
        load_samples(nan)
    empty = tmp_path / "empty.txt"
    empty.write_text("  \n")
    with pytest.raises(ValueError, match="no numbers"):
        load_samples(empty)
    with pytest.raises(FileNotFoundError, match="missing.txt"):
        load_samples(tmp_path / "missing.txt")
    with pytest.raises(IsADirectoryError, match="is a directory"):
        load_samples(tmp_path)
    latin = tmp_path / "latin.txt"
    latin.write_bytes(b"1 2\n3 \xe94\n")
    with pytest.raises(ValueError, match=r"latin\.txt, line 2: not UTF-8"):
        load_samples(latin)


def test_sample_points_are_the_grid_and_need_the_data_s_own_step():
    np.testing.assert_allclose(sample_points(101, 0.0, 0.1), np.arange(101) / 10, rtol=1e-15, atol=1e-15)
    with pytest.raises(TypeError):
        sample_points(5)  # the step is the data's own: no 2015 default


def test_loader_reads_a_byte_order_mark_and_counts_lines_by_newlines_only(tmp_path):
    bom = tmp_path / "bom.txt"
    bom.write_bytes(b"\xef\xbb\xbf1 2 3\n")
    np.testing.assert_array_equal(load_samples(bom), [1, 2, 3])
    breaks = tmp_path / "breaks.txt"
    breaks.write_text("1\f2\u2028 3\n4 x\n", encoding="utf-8")  # a form feed and U+2028 are not newlines
    with pytest.raises(ValueError, match=r"breaks\.txt, line 2: 'x' is not a number"):
        load_samples(breaks)
    crlf = tmp_path / "crlf.txt"
    crlf.write_bytes(b"1 2\r\n3 4 5\r\n")
    np.testing.assert_array_equal(load_samples(crlf), [1, 2, 3, 4, 5])


def test_loader_refuses_a_two_column_table_rather_than_interleave_it(tmp_path):
    table = tmp_path / "xy.txt"
    table.write_text("".join(f"{i / 10} {i * i / 100}\n" for i in range(101)))
    with pytest.raises(ValueError, match=r"xy\.txt: every one of its 101 lines holds two numbers"):
        load_samples(table)


@pytest.mark.parametrize("token", ["1_000", "\u0661\u0662"])
def test_loader_refuses_what_load_points_refuses_and_names_the_line(tmp_path, token):
    # Before: load_samples parsed each token with float(), which reads "1_000" as 1000 and Arabic-Indic digits
    # as 12, while load_points (numpy.loadtxt) refuses them: the same file meant different numbers to the two.
    path = tmp_path / "odd.txt"
    path.write_text(f"1 2 3\n4 {token} 6\n", encoding="utf-8")
    with pytest.raises(ValueError):
        load_points(path)
    with pytest.raises(ValueError, match=rf"odd\.txt, line 2: '{token}' is not a number"):
        load_samples(path)


def test_loader_reads_what_numpy_loadtxt_reads(tmp_path):
    rng = np.random.default_rng(3)
    values = rng.normal(scale=1e3, size=(40, 25))
    path = tmp_path / "many.txt"
    np.savetxt(path, values, fmt="%.17g")
    np.testing.assert_array_equal(load_samples(path), np.loadtxt(path).ravel())
    ragged = tmp_path / "ragged.txt"  # lines of different lengths: one series all the same
    ragged.write_text("1 2 3 # a comment\n4\n\n5 6\n")
    np.testing.assert_array_equal(load_samples(ragged), [1, 2, 3, 4, 5, 6])
