"""conftest.py: notebook kernels draw inline even when the shell running pytest sets MPLBACKEND=Agg."""

import os
import subprocess
import sys
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parents[1]


def test_nbval_kernels_draw_inline_when_the_shell_sets_MPLBACKEND_Agg(tmp_path):
    cell = nbformat.v4.new_code_cell("import matplotlib.pyplot as plt\nfig, ax = plt.subplots(figsize=(2, 1))\n"
                                     "plt.show()")
    cell.execution_count = 1
    cell.outputs = [nbformat.v4.new_output("display_data", {"text/plain": "<Figure size 200x100 with 1 Axes>"})]
    nbformat.write(nbformat.v4.new_notebook(cells=[cell]), tmp_path / "plot.ipynb")
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": str(ROOT)}
    # -p conftest loads the repository's conftest.py as a plugin: the notebook lies outside the repository
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "conftest", "-p", "no:cacheprovider",
                          "--nbval", "--nbval-current-env", "plot.ipynb"],
                         cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr
