"""Notebooks 01, 02, 03 and 04 on problems they were not written for, run through papermill as a student would
(``papermill -p NAME VALUE``), with what they print checked against closed forms, known formulas, the geometry
a scan was built from, and invariance under moving the scans."""

import os
import re
import sys
from fractions import Fraction
from pathlib import Path

import nbformat
import numpy as np
import papermill
import sympy as sp

from helpers.pointcloud import DATA_DIR, SCENE_NAMES, load_points
from helpers.pointcloud.camera import Camera, Sensor, rotation
from helpers.pointcloud.files import format_points

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"


def run(name: str, tmp_path: Path, monkeypatch, **parameters) -> list:
    """Execute notebooks/<name>.ipynb with ``parameters`` in a kernel of this interpreter; its code cells.

    Every cell runs and every figure is built, but none is rendered: the kernel's IPython profile asks the inline
    backend for no image format (what is checked is printed; rendering the PNGs is about half of a run of 04)."""
    monkeypatch.setenv("PATH", str(Path(sys.executable).parent) + os.pathsep + os.environ.get("PATH", ""))
    profile = tmp_path / "ipython" / "profile_default"
    profile.mkdir(parents=True, exist_ok=True)
    (profile / "ipython_kernel_config.py").write_text("c.InlineBackend.figure_formats = set()\n")
    monkeypatch.setenv("IPYTHONDIR", str(profile.parent))
    out = papermill.execute_notebook(NOTEBOOKS / f"{name}.ipynb", tmp_path / f"{name}.ipynb", parameters=parameters,
                                     cwd=str(NOTEBOOKS), progress_bar=False, log_output=False)
    return [c for c in out.cells if c.cell_type == "code"]


def text(cell) -> str:
    """Everything a cell printed or displayed as plain text."""
    parts = []
    for o in cell.get("outputs", []):
        parts.append(o.get("text", "") or o.get("data", {}).get("text/plain", ""))
    return "\n".join(parts)


def tagged(cells, tag: str) -> list:
    return [c for c in cells if tag in c.get("metadata", {}).get("tags", [])]


def answer(cells, part: str) -> tuple[str, str]:
    """The (official, ours) columns of one row of the answers table."""
    for line in text(tagged(cells, "answers")[0]).splitlines():
        if line.strip().startswith(part):
            columns = re.split(r"\s{2,}", line.strip())
            return columns[1], columns[2]
    raise AssertionError(f"no row {part!r} in the answers table")


def test_01_on_sqrt_over_0_1_degree_1(tmp_path, monkeypatch):
    # Closed form: the best line for sqrt on [0, 1] is x + 1/8, error 1/8, alternating at 0, 1/4, 1.
    cells = run("01_approximating_sinh", tmp_path, monkeypatch, FUNCTION="sqrt(x)", LOWER=0, UPPER=1, DEGREE=1)
    assert answer(cells, "(c) L_inf error") == ("—", "0.1250")
    assert answer(cells, "(c) best uniform p(x)") == ("—", "0.1250 + 1.0000 x")
    assert answer(cells, "(c) alternation points") == ("—", "0.0000, 0.2500, 1.0000")
    # least squares, from the normal equations on [0, 1] (Hilbert matrix): p = 4/15 + 4/5 x
    assert answer(cells, "(d) least-squares p(x)") == ("—", "0.2667 + 0.8000 x")
    lower, upper = map(float, re.match(r"([\d.]+) <= E_1\(f\) <= ([\d.]+)", text(tagged(cells, "check")[1])).groups())
    assert abs(lower - 0.125) < 1e-11 and abs(upper - 0.125) < 1e-11       # de la Vallée Poussin bounds meet at 1/8
    assert "the route p = f(c) + beta (x - c) applies: False" in "\n".join(text(c) for c in cells)
    assert "self-checks of minimax's p for f(x) = sqrt(x) on [0, 1], degree 1" in text(tagged(cells, "check")[1])
    assert "at 3 points (at least 3 needed)" in text(tagged(cells, "check")[1])  # this problem's, not sinh's


def test_01_on_abs_over_minus_1_1_degree_2(tmp_path, monkeypatch):
    # Closed forms: |x| has no Taylor series at 0; its best quadratic on [-1, 1] is x^2 + 1/8, error 1/8, reached
    # with alternating signs at -1, -1/2, 0, 1/2, 1; the Legendre projection is 3/16 + 15/16 x^2.
    cells = run("01_approximating_sinh", tmp_path, monkeypatch, FUNCTION="Abs(x)", LOWER=-1, UPPER=1, DEGREE=2)
    assert answer(cells, "(c) best uniform p(x)") == ("—", "0.1250 + 1.0000 x^{2}")
    assert answer(cells, "(c) alternation points") == ("—", "-1.0000, -0.5000, 0.0000, 0.5000, 1.0000")
    assert answer(cells, "(d) least-squares p(x)") == ("—", "0.1875 + 0.9375 x^{2}")
    part_a = text(next(c for c in cells if "coefficients = " in c.source)) + text(tagged(cells, "check")[0])
    assert "DiracDelta" not in part_a and r"\delta" not in part_a and "0 values of k" not in part_a
    assert "no general term to check: f has no Taylor series about c" in part_a
    assert "self-checks of minimax's p for f(x) = Abs(x) on [-1, 1], degree 2" in text(tagged(cells, "check")[1])
    assert "at 5 points (at least 4 needed)" in text(tagged(cells, "check")[1])


def exact_samples(f, xs, digits: int = 15) -> str:
    """f at the rational points xs, each rounded to ``digits`` significant digits (the data file's text)."""
    return " ".join(f"{float(f(t)):.{digits - 1}e}" for t in xs) + "\n"


def math_answers(cells) -> dict:
    """The answers of notebooks 02 and 03, a LaTeX array (part & official & ours): {part: (official, ours)}."""
    body = text(tagged(cells, "answers")[0]).split(r"\hline", 1)[1].rsplit(r"\end{array}", 1)[0]
    rows = [[c.strip() for c in row.split("&")] for row in body.split(r" \\ ")]
    return {r[0]: (r[1], r[2]) for r in rows}


def test_02_on_a_generated_file_with_another_break_and_grid(tmp_path, monkeypatch):
    # Known formula: a quadratic up to x = 5/2, then the same plus (x - 5/2)^3 / 4, which keeps f, f' and f''
    # continuous (C^2; only f''' jumps, by 3/2: Delta^2 has no step, Delta^3 steps, Delta^4 bursts at x = 5/2),
    # sampled at x_i = 1 + i/20, i = 0..60 (on [1, 4]), written with 15 significant digits.
    x = sp.Symbol("x")
    left = 3 - x + 2 * x**2
    right = sp.expand(left + (x - sp.Rational(5, 2)) ** 3 / 4)
    xs = [1 + Fraction(i, 20) for i in range(61)]
    f = lambda t: left.subs(x, sp.Rational(t.numerator, t.denominator)) if t <= Fraction(5, 2) else \
        right.subs(x, sp.Rational(t.numerator, t.denominator))
    data = tmp_path / "generated.txt"
    data.write_text(exact_samples(f, xs))
    cells = run("02_identifying_a_function", tmp_path, monkeypatch, DATA=str(data), X0=1.0, STEP=0.05, DIGITS=15)
    answers = math_answers(cells)
    assert answers[r"\text{break}"] == (r"\text{—}", "x = 2.5")
    pieces = [r"\text{piece 1: } 1 \le x \le 2.5", r"\text{piece 2: } 2.5 < x \le 4"]
    assert list(answers)[1:] == pieces
    for formula, truth in zip((answers[p][1] for p in pieces), (left, right)):
        assert sp.expand(parse_latex_sum(formula, x) - truth) == 0, formula
    # the assignment's route (differences, then lstsq on 1, x, x^2 and 1, x, x^2, x^3) finds the same fractions
    assert "identify and the route agree exactly: True" in text(tagged(cells, "check")[-1])


def parse_latex_sum(formula: str, x: sp.Symbol) -> sp.Expr:
    """A sum printed by helpers.candidates (``-\\frac{75}{2} + \\frac{75}{2} x - x^{2}``) as sympy."""
    plain = re.sub(r"\\frac\{(-?\d+)\}\{(\d+)\}", r"(\1/\2)", formula).replace("^{", "**(").replace("}", ")")
    plain = re.sub(r"(\d|\))\s+x", r"\1*x", plain)
    return sp.sympify(plain, locals={"x": x})


def test_03_on_other_degrees(tmp_path, monkeypatch):
    # T_3 = 4x^3 - 3x and T_5 = 16x^5 - 20x^3 + 5x (sympy.chebyshevt); m + n = 8 is even, so parity says nothing,
    # yet <T_3, T_5> = 0 (orthogonality); the Gram matrix of T_0 .. T_9 stays diag(pi, pi/2, ...).
    cells = run("03_chebyshev_polynomials", tmp_path, monkeypatch, M=3, N=5, GRAM_MAX=9, MINIMAX_MAX=5, PLOT_DEGREE=4)
    answers = math_answers(cells)
    x = sp.Symbol("x")
    for k in (3, 5):
        official, ours = answers[rf"(a)\ T_{{{k}}}(x)"]
        assert official == r"\text{—}" and sp.expand(parse_latex_sum(ours, x) - sp.chebyshevt(k, x)) == 0
    assert answers[r"(a)\ \langle T_{3}, T_{5} \rangle"][1] == "0"
    assert answers[r"(b)\ \Vert T_n \Vert,\ n \ge 1"][1] == r"\sqrt{\frac{\pi}{2}}"
    printed = "\n".join(text(c) for c in cells)
    assert "the integrand is odd: False" in printed and "for T_0 ... T_9" in printed


# ---------------------------------------------------------------- notebook 04 on other scans

def surfaces_of_d(cells) -> dict:
    """The table of (d): {name: (normal, offset, points)} as printed."""
    row = re.compile(r"^\s*(floor|ceiling|left wall|right wall)\s+\(([^)]*)\)\s+([-\d.]+)\s+(\d+)\s*$")
    for cell in cells:
        found = [row.match(line) for line in text(cell).splitlines()]
        found = [m for m in found if m]
        if len(found) == 4:
            return {m[1]: (np.array([float(v) for v in m[2].split(",")]), float(m[3]), int(m[4])) for m in found}
    raise AssertionError("no table of four named surfaces")


def directions(up, right) -> dict:
    """Notebook 04's UP and RIGHT parameters (lists of floats, as papermill passes them)."""
    return {"UP": [float(v) for v in up], "RIGHT": [float(v) for v in right]}


def course_folder(tmp_path: Path, points: dict) -> str:
    """A DATA_DIR whose course/ subfolder holds a scan per name: the given points, else the bundled scan."""
    course = tmp_path / "scans" / "course"
    course.mkdir(parents=True)
    for name in SCENE_NAMES:
        (course / f"{name}.txt").write_text(format_points(points[name]) if name in points
                                            else (DATA_DIR / f"{name}.txt").read_text())
    return str(tmp_path / "scans")


def words(row: str) -> list:
    return re.findall(r"[a-z][a-z ]*[a-z]", row)


def numbers(row: str) -> list:
    return [float(v) for v in re.findall(r"-?\d+\.?\d*", row)]


def test_04_on_a_hallway_seen_from_outside_its_box(tmp_path, monkeypatch):
    # A square tube 2 m across (floor y = +1, ceiling y = -1, walls x = -1 and x = +1 in a world whose y points
    # down), 4,200 points uniform on each surface, seen by a Kinect standing 1.8 m right of the axis and 1.5 m
    # above it (outside the box), yawed 20 and pitched 25 degrees so that the whole tube is in its field of view:
    # both walls face the camera with normals pointing the same way, and so do floor and ceiling.  In the
    # camera's frame each surface is the plane R^T n . p = n . (p_w - position), so its distance from the camera
    # is known: floor 2.5 m, ceiling 0.5, left wall 2.8, right wall 0.8, at least 0.3 m apart, so a swapped
    # name is off by that much.  A sequential-RANSAC plane may lean a degree or so at a
    # corner (notebook 04, (d)), which moves its offset by up to a few centimetres: the bound is 5 cm.
    rng = np.random.default_rng(5)
    walls = []
    for axis, value in ((1, 1.0), (1, -1.0), (0, -1.0), (0, 1.0)):
        p = np.empty((4200, 3))
        p[:, axis], p[:, 1 - axis], p[:, 2] = value, rng.uniform(-1, 1, 4200), rng.uniform(2.6, 5.4, 4200)
        walls.append(p)
    camera = Camera(position=[1.8, -1.5, 0.0], rotation=rotation(yaw_deg=-20.0, pitch_deg=25.0))
    seen = camera.to_camera(np.vstack(walls))
    fov = np.tan(np.radians(np.array(camera.fov_deg) / 2))
    assert np.all(seen[:, 2] > 0) and np.all(np.abs(seen[:, :2] / seen[:, 2:]) <= fov)  # all in view
    z = Sensor().measure(seen[:, 2], np.zeros(len(seen)), np.random.default_rng(6))
    kept = np.isfinite(z)
    seen = seen[kept] * (z[kept] / seen[kept, 2])[:, None]  # each point moved along its ray to its measured depth
    up, right = camera.rotation.T @ [0, -1, 0], camera.rotation.T @ [1, 0, 0]
    cells = run("04_planes_in_point_clouds", tmp_path, monkeypatch,
                DATA_DIR=course_folder(tmp_path, {"clean_hallway": seen}), **directions(up, right))
    surfaces = surfaces_of_d(cells)
    for name, offset, direction in (("floor", 2.5, up), ("ceiling", 0.5, up), ("left wall", 2.8, right),
                                    ("right wall", 0.8, right)):
        normal, found, count = surfaces[name]
        assert abs(found - offset) < 0.05 and abs(normal @ direction) > 0.999, (name, normal, found)
        assert count > 2500, (name, count)


def test_04_on_the_course_scans_turned_upside_down_about_the_view_axis_and_moved(tmp_path, monkeypatch):
    # The course's folder layout (data/course/), holding every bundled scan turned 160 degrees about the camera's
    # z axis (nearly upside down) and moved 3 m sideways, with UP and RIGHT turned alike. The notebook says it
    # read the course's scans and prints no truth beside them (a course scan has none). The depths are unchanged,
    # so every threshold is too, and the surfaces, their names, counts, smoothness scores, obstacle-free areas and
    # the safest surface are those of the bundled scans, as their stored outputs show (nbval keeps those true), up
    # to the files' 5 significant digits; with UP and RIGHT left at their defaults the floor would be named the
    # ceiling and the walls swapped. (The roughness beyond the sensor is not compared: the sensor's share needs the
    # points in the camera's frame, which a moved scan has left.) The verdict names the surface its rule picks,
    # with a reason for each of the four surfaces.
    turn = rotation(roll_deg=160.0)
    turned = {name: load_points(DATA_DIR / f"{name}.txt") @ turn.T + [3, 0, 0] for name in SCENE_NAMES}
    moved = run("04_planes_in_point_clouds", tmp_path, monkeypatch, DATA_DIR=course_folder(tmp_path, turned),
                **directions(turn @ [0, -1, 0], turn @ [1, 0, 0]))
    printed = "\n".join(text(c) for c in moved)
    assert "Using the course's own scan" in printed and "round 1:" not in printed  # no truth beside them
    assert not any(text(c).startswith("truth / ours") for c in moved)  # not even an empty table
    bundled = [c for c in nbformat.read(NOTEBOOKS / "04_planes_in_point_clouds.ipynb", as_version=4).cells
               if c.cell_type == "code"]  # its stored outputs, which nbval keeps true to the bundled scans
    for part in ("(c) robust fit", "(d) clean hallway", "(e) safest surface"):
        theirs, ours = answer(bundled, part)[1], answer(moved, part)[1]
        assert words(ours) == words(theirs), (part, ours, theirs)
        assert np.allclose(numbers(ours), numbers(theirs), rtol=0.02, atol=0.01), (part, ours, theirs)
    ours, theirs = answer(moved, "(e) smoothness")[1], answer(bundled, "(e) smoothness")[1]
    assert np.allclose(numbers(ours), numbers(theirs), rtol=0.01)
    verdict = next(text(c) for c in moved if text(c).startswith("rule:"))
    safest = re.search(r"^safest: the (.+)$", verdict, re.MULTILINE)[1]
    reasons = dict(re.findall(r"^  (floor|ceiling|left wall|right wall): (.+)$", verdict, re.MULTILINE))
    assert safest == "ceiling" and sorted(reasons) == ["ceiling", "floor", "left wall", "right wall"]  # the bundled
    assert "most obstacle-free area" in reasons[safest]
    assert all(not why.startswith("smooth enough") or "less free area" in why for nm, why in reasons.items()
               if nm != safest)
    assert answer(moved, "(e) safest surface")[1].startswith(safest)


def test_04_on_scans_the_simulator_made_from_another_seed(tmp_path, monkeypatch):
    # The course's folder layout (data/course/) holding scans of other data, simulated from seed 7: the notebook
    # says which scans it read and prints no truth beside them, and its verdict names the surface its rule picks,
    # with a reason for each of the four surfaces.
    from helpers.pointcloud import simulate
    scans = {name: simulate(name, seed=7).points for name in SCENE_NAMES}
    cells = run("04_planes_in_point_clouds", tmp_path, monkeypatch, DATA_DIR=course_folder(tmp_path, scans))
    printed = "\n".join(text(c) for c in cells)
    assert "Using the course's own scan" in printed and "round 1:" not in printed  # no truth beside them
    verdict = next(text(c) for c in cells if text(c).startswith("rule:"))
    safest = re.search(r"^safest: the (.+)$", verdict, re.MULTILINE)[1]
    reasons = dict(re.findall(r"^  (floor|ceiling|left wall|right wall): (.+)$", verdict, re.MULTILINE))
    assert sorted(reasons) == ["ceiling", "floor", "left wall", "right wall"]
    assert "most obstacle-free area" in reasons[safest]
    assert answer(cells, "(e) safest surface")[1].startswith(safest)
