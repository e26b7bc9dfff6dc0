"""Problem 4: planes in point clouds, and the simulated depth camera that made the bundled scans.

Everything a notebook needs imports from here; the figures, :mod:`.scene_plots` and :mod:`.plane_plots`, as
modules.  ``python -m helpers.pointcloud --out DIR`` rewrites the bundled scans.
"""

from helpers.pointcloud.camera import Camera, Capsule, Ellipsoid, Rectangle, Sensor, Triangle, cast, rotation
from helpers.pointcloud.files import (DATA_DIR, ScanSource, data_folder, format_points, load_points, load_truth,
                                      locate_scan, truth_json, write_scan)
from helpers.pointcloud.hallway import HALLWAY_SIGMAS, candidate_planes, chosen_planes, find_planes, hallway_names
from helpers.pointcloud.planes import (Plane, fit_graph_plane, fit_plane,
                                       mean_distance, rms_distance, rotation_between, smoothness)
from helpers.pointcloud.ransac import (BATCH, FIRST_BATCH, PlaneResult, local_optimisation, ransac_plane,
                                       required_iterations)
from helpers.pointcloud.scenes import (SCENE_NAMES, Part, Scan, Scene, Surface, Truth, box_faces, cat, flat_wall,
                                       scene, simulate)
from helpers.pointcloud.surface_noise import (CORE_SIGMAS, MAX_INCIDENCE_DEG, Roughness, kinect_sigma,
                                              noise_threshold, own_roughness, sensor_rms)
from helpers.pointcloud.surfaces import (CELL, MAX_ROUGHNESS, REACH, Footprint, SafestSurface, SurfaceReport, TruthRow,
                                         against_truth, footprint, occupied_share, sequential_ransac,
                                         standing, survey, verdict)

__all__ = ["BATCH", "CELL", "CORE_SIGMAS", "Camera", "Capsule", "DATA_DIR", "Ellipsoid", "FIRST_BATCH", "Footprint",
           "HALLWAY_SIGMAS", "MAX_INCIDENCE_DEG", "MAX_ROUGHNESS", "Part", "Plane", "PlaneResult", "REACH", "Rectangle",
           "Roughness", "SCENE_NAMES", "SafestSurface", "Scan", "ScanSource", "Scene", "Sensor", "Surface",
           "SurfaceReport", "Triangle", "Truth", "TruthRow", "against_truth", "box_faces", "candidate_planes", "cast",
           "cat", "chosen_planes", "data_folder", "find_planes", "fit_graph_plane", "fit_plane", "flat_wall",
           "footprint", "format_points", "hallway_names", "kinect_sigma", "load_points", "load_truth",
           "local_optimisation", "locate_scan", "mean_distance", "noise_threshold", "occupied_share", "own_roughness",
           "ransac_plane", "required_iterations", "rms_distance", "rotation", "rotation_between", "scene", "sensor_rms",
           "sequential_ransac", "simulate", "smoothness", "standing", "survey", "truth_json", "verdict", "write_scan"]
