"""Helpers for the 16-811 Assignment 3 notebook companion.

One module per concept, each importable on its own:

Problem 1 — approximation
- ``helpers.approx``          best uniform (Remez) and least-squares (Legendre) polynomials
- ``helpers.norms``           sup and L2 norms of a function on an interval, its local extrema, checked evaluation
- ``helpers.equioscillation`` the de la Vallée Poussin bounds that certify a best uniform approximation
- ``helpers.taylor``          Taylor series with a symbolic general term and exact partial sums (sympy)
- ``helpers.approx_plots``    the figures of notebook 01

Problem 2 — identifying a function from samples
- ``helpers.candidates``      the candidate functions (powers, sines, cosines) on an interval, how sums print
- ``helpers.sparse_fit``      SVD least squares and the search for the sparsest exact combination
- ``helpers.samples``         reading a samples file, the sample grid, checking (x, y)
- ``helpers.identify``        breakpoints and the piecewise model
- ``helpers.identify_plots``  the figures of notebook 02

Problem 3 — Chebyshev polynomials
- ``helpers.chebyshev``       Tₙ derived from cos nθ (numbers by Clenshaw), the weighted inner product, lengths
- ``helpers.chebyshev_plots`` the figures of notebook 03

Problem 4 — planes in point clouds: the subpackage ``helpers.pointcloud`` (its ``__init__`` exports the API)
- ``helpers.pointcloud.camera``         a Kinect-v1-like depth camera: rays, shapes, exact intersections, noise
- ``helpers.pointcloud.scenes``         the four simulated scenes and their ground truth
- ``helpers.pointcloud.files``          point clouds in the course's format, locating the course's own files, the
                                        bundled scans' files and ground truth; ``python -m helpers.pointcloud``
- ``helpers.pointcloud.planes``         the plane, total-least-squares fits, smoothness
- ``helpers.pointcloud.surface_noise``  the sensor's depth noise on a surface, inlier thresholds, own roughness
- ``helpers.pointcloud.ransac``         RANSAC for one dominant plane, with local optimisation
- ``helpers.pointcloud.hallway``        candidate patches, the floor, ceiling and walls, named by position
- ``helpers.pointcloud.surfaces``       sequential RANSAC; obstacles, roughness and the verdict of part (e)
- ``helpers.pointcloud.plane_plots``    the figures of notebook 04
- ``helpers.pointcloud.scene_plots``    the figures of the sensor appendix and the shared 3D view of a cloud

Practice — the assignment with its solutions blanked (``python docs/practice.py``)
- ``helpers.self_checks``     verdicts on a student's answers that say what is wrong without giving the answer

Shared
- ``helpers.checks``          the input checks every module uses (TypeError for a type, ValueError for a value)
- ``helpers.parameters``      a notebook's parameters cell read: a sympy-readable function, exact interval ends, paths
- ``helpers.plotting``        the companion's one figure style (inline in any Jupyter kernel)
- ``helpers.display``         small tables and LaTeX for notebook output
"""

__all__: list[str] = []
