"""Helpers for the 16-811 Assignment 3 notebook companion: one module per concept, each importable on its own and
described by its docstring.

- Problem 1: ``approx``, ``norms``, ``equioscillation``, ``taylor``, ``approx_plots``
- Problem 2: ``candidates``, ``sparse_fit``, ``identify``, ``samples``, ``identify_plots``
- Problem 3: ``chebyshev``, ``chebyshev_plots``
- Problem 4: the subpackage ``pointcloud`` (its ``__init__`` exports the API)
- The practice edition: ``self_checks``; shared: ``checks``, ``parameters``, ``plotting``, ``display``, ``atomic``
"""

__all__: list[str] = []
