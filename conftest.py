"""Test-session settings that must hold whatever shell runs ``python -m pytest``.

Matplotlib backends.  The notebook kernels that nbval starts inherit this process's environment, and an
IPython kernel keeps a ``MPLBACKEND`` it inherits (it picks the inline backend only when none is set).  A
headless shell (CI, a server) often sets ``MPLBACKEND=Agg``: the kernels would then draw off-screen, every
plot cell would lose its ``<Figure ...>`` output and strict nbval would fail.  So the kernels are told to
draw inline, and this process itself (the unit tests) draws off-screen with Agg, never in a window.
"""

import os

import matplotlib

INLINE = "module://matplotlib_inline.backend_inline"

matplotlib.use("Agg")  # this process: off-screen (set before pyplot is imported anywhere)
os.environ["MPLBACKEND"] = INLINE  # the kernels started from here (matplotlib reads it only at import)
