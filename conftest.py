"""Test-session settings: the unit tests draw off-screen with Agg, never in a window.

The notebooks' kernels choose their own backend: each notebook's imports cell says ``%matplotlib inline``,
which holds whatever ``MPLBACKEND`` the shell sets (``.ci/run`` sets ``Agg``, as headless servers do).
"""

import matplotlib

matplotlib.use("Agg")
