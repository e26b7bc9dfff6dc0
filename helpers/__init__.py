"""Helpers for the 16-811 Assignment 3 notebook companion.

One module per concept, each importable on its own:

Problem 1 — approximation
- ``helpers.approx``          best uniform (Remez) and least-squares (Legendre) polynomials
- ``helpers.norms``           sup and L2 norms of a function on an interval, its local extrema, input checks
- ``helpers.taylor``          Taylor series with a symbolic general term and exact partial sums (sympy)
- ``helpers.approx_plots``    the figures of notebook 01

Problem 2 — identifying a function from samples
- ``helpers.dictionary``      the candidate functions (powers, sines, cosines) on an interval
- ``helpers.sparse``          SVD least squares and the search for the sparsest exact combination
- ``helpers.fitting``         breakpoints, the piecewise model, the samples loader
- ``helpers.fitting_plots``   the figures of notebook 02

Problem 3 — Chebyshev polynomials
- ``helpers.chebyshev``       Tₙ derived from cos nθ, the weighted inner product, lengths (sympy)
- ``helpers.chebyshev_plots`` the figures of notebook 03

Problem 4 — planes in point clouds
- ``helpers.camera``          a Kinect-v1-like depth camera: rays, shapes, exact intersections, sensor noise
- ``helpers.scenes``          the four simulated scenes and their ground truth, ``python -m helpers.scenes``
- ``helpers.scan_files``      the bundled scans' files: writing them, reading their ground truth
- ``helpers.io``              loading point clouds in the course's format, locating the course's own files
- ``helpers.scene_plots``     the figures of notebook 00 and the shared 3D view of a point cloud
- ``helpers.planes``          the plane, total-least-squares fits, smoothness
- ``helpers.surface_noise``   the sensor's depth noise on a surface, inlier thresholds, the surface's own roughness
- ``helpers.ransac``          RANSAC for one dominant plane
- ``helpers.hallway``         the floor, ceiling and walls of a hallway
- ``helpers.plane_plots``     the figures of notebook 04

Shared
- ``helpers.plotting``        the companion's one figure style
- ``helpers.display``         small tables and LaTeX for notebook output
"""

__all__: list[str] = []
