"""Test-session settings.

- The unit tests draw off-screen with Agg, never in a window, and every figure is closed after each test.  The
  notebooks' kernels choose their own backend: each notebook's imports cell says ``%matplotlib inline``, which
  holds whatever ``MPLBACKEND`` the shell sets (``.ci/run`` sets ``Agg``, as headless servers do).
- On pytest-xdist's workers (``--dist loadgroup`` in pyproject.toml) the cells of one notebook stay together,
  in order, on one worker, as nbval needs (they share its kernel); every other test goes wherever a worker
  is free.
- Numerical libraries use one thread per test worker (OpenBLAS, unless the shell sets it): two workers on a
  two-core machine, each with its own threads, would fight over the cores (measured: 75 s -> 68-71 s).
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy is first imported, here or in a kernel

import matplotlib  # noqa: E402
import pytest

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(items):
    for item in items:
        if item.path.suffix == ".ipynb":
            item.add_marker(pytest.mark.xdist_group(item.path.name))
