"""Helpers for the 16-811 Assignment 3 notebook companion.

One module per concept, each importable on its own:

- ``helpers.approx``     best uniform (Remez) and least-squares polynomial approximation, norms, Taylor series
- ``helpers.fitting``    identification of sparse (piecewise) polynomial/trigonometric functions from samples
- ``helpers.chebyshev``  Chebyshev polynomials derived symbolically, the weighted inner product
- ``helpers.scenes``     a Kinect-v1-like depth camera simulator and the bundled scans
- ``helpers.io``         loading point clouds in the course's format
- ``helpers.planes``     plane fitting, RANSAC, multi-plane extraction, smoothness
- ``helpers.plotting``   the companion's one figure style
- ``helpers.display``    small tables and LaTeX for notebook output
- ``helpers.render``     execute the notebooks and write the static site
"""

__all__ = []
