"""Test-session settings.

- The unit tests draw off-screen with Agg, never in a window.  The notebooks' kernels choose their own
  backend: each notebook's imports cell says ``%matplotlib inline``, which holds whatever ``MPLBACKEND`` the
  shell sets (``.ci/run`` sets ``Agg``, as headless servers do).
- On pytest-xdist's workers (``--dist loadgroup`` in pyproject.toml) the cells of one notebook stay together,
  in order, on one worker, as nbval needs (they share its kernel); every other test goes wherever a worker
  is free.
"""

import matplotlib
import pytest

matplotlib.use("Agg")


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(items):
    for item in items:
        if item.path.suffix == ".ipynb":
            item.add_marker(pytest.mark.xdist_group(item.path.name))
