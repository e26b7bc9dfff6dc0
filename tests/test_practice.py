"""Tests of docs/practice.py on small synthetic notebooks (solution regions blanked, the answers cell and every
output gone, the rest kept, unbalanced markers refused, atomic writes keeping the mode, and an unfilled practice
notebook that runs until its first NotImplementedError), and on the chapters, whose execution strict nbval proves:
their practice editions hide the answers and stop at the first region, and with the solutions put back they are
the chapters less the answers cell, whose stored self-checks show ✓ only."""

import ast
import importlib.util
import os
import stat
import symtable
import sys
from pathlib import Path

import nbformat
import pytest
from IPython.core.inputtransformer2 import TransformerManager
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook, new_output

ROOT = Path(__file__).resolve().parents[1]
spec = importlib.util.spec_from_file_location("practice_script", ROOT / "docs" / "practice.py")
practice = importlib.util.module_from_spec(spec)
spec.loader.exec_module(practice)

ROUTE = "x = 2\n### BEGIN SOLUTION\nanswer = 6 * 7\nslope = answer / x\n### END SOLUTION\nprint(answer)"


def chapter(route=ROUTE) -> nbformat.NotebookNode:
    """A chapter: statement, parameters, answers table, a route cell with a solution region and output, a check."""
    cells = [
        new_markdown_cell("# Problem\nCompute the answer.\n### BEGIN SOLUTION\nIt is 42.\n### END SOLUTION"),
        new_code_cell("N = 7", metadata={"tags": ["parameters"]}, execution_count=1),
        new_markdown_cell("| part | official | ours |\n|---|---|---|\n| a | 42 | 42 |", metadata={"tags": ["answers"]}),
        new_code_cell(route, execution_count=2, outputs=[new_output("stream", name="stdout", text="42\n")]),
        new_code_cell("def helper():\n    ### BEGIN SOLUTION\n    return 42\n    ### END SOLUTION",
                      metadata={"tags": ["check"]}, execution_count=3),
    ]
    return new_notebook(cells=cells, metadata={"kernelspec": {"name": "python3", "display_name": "Python 3",
                                                              "language": "python"}})


def write(nb, path: Path) -> Path:
    nbformat.write(nb, path)
    return path


def test_regions_replaced_answers_and_outputs_gone(tmp_path):
    source = write(chapter(), tmp_path / "01_demo.ipynb")
    before = source.read_bytes()
    practice.main(["--out", str(tmp_path / "out"), str(source)])
    nb = nbformat.read(tmp_path / "out" / "01_demo.ipynb", as_version=4)
    nbformat.validate(nb)
    sources = [c.source for c in nb.cells]
    assert sources[0] == "# Problem\nCompute the answer.\nYOUR ANSWER HERE" and sources[1] == "N = 7"  # statement kept
    assert not any("answers" in c.metadata.get("tags", []) for c in nb.cells) and len(nb.cells) == 4
    assert sources[2] == "x = 2\n# YOUR CODE HERE\nraise NotImplementedError\nprint(answer)"
    assert sources[3] == "def helper():\n    # YOUR CODE HERE\n    raise NotImplementedError"  # indentation kept
    assert all(c.outputs == [] and c.execution_count is None for c in nb.cells if c.cell_type == "code")
    text = "\n".join(c.source + str(c.get("outputs", "")) for c in nb.cells)  # every source and output
    assert "42" not in text and "6 * 7" not in text and "SOLUTION" not in text
    assert source.read_bytes() == before  # the chapter itself is untouched


@pytest.mark.parametrize("route, problem", [
    ("### BEGIN SOLUTION\nanswer = 42", "without an '### END SOLUTION'"),
    ("answer = 42\n### END SOLUTION", "without a BEGIN"),
    ("### BEGIN SOLUTION\n### BEGIN SOLUTION\nanswer = 42\n### END SOLUTION", "inside a region"),
])
def test_unbalanced_markers_are_refused_naming_notebook_and_cell(tmp_path, capsys, route, problem):
    good = write(chapter(), tmp_path / "01_good.ipynb")
    bad = write(chapter(route), tmp_path / "02_bad.ipynb")
    with pytest.raises(SystemExit) as refused:
        practice.main(["--out", str(tmp_path / "out"), str(good), str(bad)])
    assert str(refused.value).startswith("practice: 02_bad.ipynb, cell 4: ") and problem in str(refused.value)
    assert not (tmp_path / "out").exists()  # nothing written, not even the good notebook


def test_markdown_regions_may_hide_in_html_comments(tmp_path):
    nb = chapter()  # Jupyter and the site show neither marker; a comment left open is no marker
    nb.cells[0].source = "# Problem\n<!-- ### BEGIN SOLUTION -->\nIt is 42.\n<!-- ### END SOLUTION -->\nShow it."
    edition = practice.practice(nb, "01_demo.ipynb")
    assert edition.cells[0].source == "# Problem\nYOUR ANSWER HERE\nShow it."
    assert not practice.MARKER.search("<!-- ### BEGIN SOLUTION\n### END SOLUTION -->")


def test_the_site_links_a_chapter_to_its_practice_edition_only_if_it_has_regions():
    sys.path.insert(0, str(ROOT / "docs" / "_ext"))
    # the site's extension (docs/_ext/companion_site.py)
    from companion_site import link_practice

    linked = link_practice(nbformat.from_dict(chapter()), "../practice/01_demo.ipynb")
    title, blank, link, *_ = linked.cells[0].source.split("\n")
    assert (title, blank) == ("# Problem", "") and 'href="../practice/01_demo.ipynb" download' in link
    plain = chapter("pass")
    plain.cells[0].source, plain.cells[4].source = "# Appendix", "pass"
    assert link_practice(nbformat.from_dict(plain), "x")["cells"][0]["source"] == "# Appendix"


def test_a_notebook_named_is_written_even_without_regions(tmp_path, capsys):
    nb = chapter("print(6 * 7)")
    nb.cells[0].source, nb.cells[4].source = "# Problem", "pass"
    plain = write(nb, tmp_path / "05_plain.ipynb")
    practice.main(["--out", str(tmp_path / "out"), str(plain)])
    assert capsys.readouterr().out.endswith(": 05_plain.ipynb\n")
    written = nbformat.read(tmp_path / "out" / "05_plain.ipynb", as_version=4)
    assert [c.source for c in written.cells] == ["# Problem", "N = 7", "print(6 * 7)", "pass"]


def test_write_is_atomic_and_keeps_the_mode(tmp_path):
    source = write(chapter(), tmp_path / "01_demo.ipynb")
    out = tmp_path / "out"
    practice.main(["--out", str(out), str(source)])  # the write itself: tests/test_atomic.py
    os.chmod(out / "01_demo.ipynb", 0o604)
    practice.main(["--out", str(out), str(source)])
    assert stat.S_IMODE((out / "01_demo.ipynb").stat().st_mode) == 0o604  # a file replaced keeps its own
    assert sorted(p.name for p in out.iterdir()) == ["01_demo.ipynb"]  # no temporary file left


def test_unfilled_practice_notebook_runs_until_its_first_not_implemented_error(tmp_path):
    source = write(chapter(), tmp_path / "01_demo.ipynb")
    practice.main(["--out", str(tmp_path / "out"), str(source)])
    nb = nbformat.read(tmp_path / "out" / "01_demo.ipynb", as_version=4)
    client = NotebookClient(nb, timeout=60, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}})
    with pytest.raises(CellExecutionError, match="NotImplementedError"):
        client.execute()
    ran = [c for c in nb.cells if c.cell_type == "code" and c.execution_count is not None]
    assert [c.source for c in ran] == ["N = 7", nb.cells[2].source]  # the parameters ran, then the route stopped
    assert nb.cells[3].execution_count is None  # nothing after it ran


def test_default_is_the_chapters_with_solution_regions(tmp_path, capsys, monkeypatch):
    chapters = tmp_path / "repo" / "notebooks"
    chapters.mkdir(parents=True)
    write(chapter(), chapters / "01_demo.ipynb")
    plain = chapter("pass")
    plain.cells[0].source, plain.cells[4].source = "# Appendix", "pass"
    write(plain, chapters / "05_appendix.ipynb")
    monkeypatch.setattr(practice, "ROOT", tmp_path / "repo")
    practice.main(["--out", str(tmp_path / "out")])
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["01_demo.ipynb"]
    assert capsys.readouterr().out.endswith(": 01_demo.ipynb\n")


# The chapters themselves, once their solution regions are marked: the figures the practice edition must not show
# (the official answers and ours, as the notebooks write them), and where an unfilled one must stop.
ANSWERS = {
    "01_approximating_sinh.ipynb": ["1.6002", "0.4264", "0.5953", "1.4616", "0.5019", "0.7037", "1.0472"],
    "02_identifying_a_function.ipynb": ["37.5", "7.5x", "7.5 x", "0.5x^3", "0.5 x^3", "10x - x^2", "10 x - x**2"],
    "03_chebyshev_polynomials.ipynb": ["32x^6", "32 x^{6}", "32*x**6", "112x^5", "112 x^{5}", "112*x**5",
                                       r"\sqrt{\pi/2}", "sqrt(pi/2)"],
    "04_planes_in_point_clouds.ipynb": ["0.002737", "0.00271", "6.49", "35.7", "7.73"],
}


def marked_chapter(name: str) -> nbformat.NotebookNode:
    """The chapter ``name`` of notebooks/, skipping the test if it has no solution region."""
    nb = nbformat.read(ROOT / "notebooks" / name, as_version=4)
    if not any(practice.MARKER.search(cell.source) for cell in nb.cells):
        pytest.skip(f"{name}: no solution region marked yet")
    return nb


def execute_beside_the_chapters(nb: nbformat.NotebookNode) -> None:
    """Run ``nb`` in a fresh kernel from notebooks/, where the chapters' relative paths (../data) hold."""
    NotebookClient(nb, timeout=600, kernel_name="python3",
                   resources={"metadata": {"path": str(ROOT / "notebooks")}}).execute()


def top_level_names(source: str) -> tuple[set, set]:
    """The names a code cell binds at top level, and those it reads before binding them (statement by statement,
    in functions and comprehensions too)."""
    bound, read_first = set(), set()
    for statement in ast.parse(TransformerManager().transform_cell(source)).body:
        scope = symtable.symtable(ast.unparse(statement), "cell", "exec")
        inner = [s for child in scope.get_children() for s in child.get_symbols() if s.is_global()]
        symbols = scope.get_symbols() + inner
        read_first |= {s.get_name() for s in symbols if s.is_referenced()} - bound
        bound |= {s.get_name() for s in scope.get_symbols() if s.is_assigned() or s.is_imported()}
    return bound, read_first


@pytest.mark.parametrize("name", sorted(ANSWERS))
def test_chapter_practice_edition_hides_the_answers_and_stops_at_the_first_region(name):
    # Up to its first region the edition is the chapter less its answers cell (which binds nothing another cell
    # reads: the test below), and strict nbval runs the chapter. So a first filler at the top level of its cell is
    # reached, and raises; one inside a block is reached only if the block runs: that chapter is run.
    edition = practice.practice(marked_chapter(name), name)
    text = "\n".join(cell.source for cell in edition.cells)
    assert [a for a in ANSWERS[name] if a in text] == []
    code = [cell.source for cell in edition.cells if cell.cell_type == "code"]
    for source in code:  # every cell a student runs is Python, each filler indented to fit
        compile(TransformerManager().transform_cell(source), name, "exec")
    first = next(source for source in code if "raise NotImplementedError" in source)
    if "raise NotImplementedError" not in first.splitlines():
        with pytest.raises(CellExecutionError) as stopped:
            execute_beside_the_chapters(edition)
        assert stopped.value.ename == "NotImplementedError"  # not a NameError for something the answers cell defined


@pytest.mark.parametrize("name", sorted(ANSWERS))
def test_chapter_with_its_solutions_put_back_is_the_chapter_without_its_answers_and_passes_every_self_check(name):
    # Strict nbval executes each chapter and proves its stored outputs current (in the same `python -m pytest`; run
    # alone, this test trusts the stored outputs); the solutions put back give the chapter's own cells less the
    # answers cell, which binds nothing another cell reads: so they run as the chapter does, and the chapter's
    # stored self-check verdicts are theirs.
    nb = marked_chapter(name)
    for cell in nb.cells:  # the official solution code put back: the markers dropped, the code kept
        cell.source = "\n".join(line for line in cell.source.splitlines() if not practice.MARKER.match(line))
    filled = practice.practice(nb, name)  # without the answers cell, as a student's notebook is
    answers, = [c for c in nb.cells if "answers" in c.metadata.get("tags", [])]
    assert [c.source for c in filled.cells] == [c.source for c in nb.cells if c is not answers]
    answers_binds = top_level_names(answers.source)[0]
    for cell in filled.cells:
        if cell.cell_type == "code":
            compile(TransformerManager().transform_cell(cell.source), name, "exec")  # no block left empty
            assert top_level_names(cell.source)[1] & answers_binds == set(), cell.source
    checked = [c for c in nb.cells if c.cell_type == "code" and "self_checks." in c.source]
    shown = [[o.get("text", "") + str(o.get("data", {}).get("text/plain", "")) for o in c.outputs] for c in checked]
    assert len(checked) >= 2 and all(any("✓ " in text for text in texts) for texts in shown)  # a ✓ in each
    assert [text for texts in shown for text in texts if "✗ " in text] == []
