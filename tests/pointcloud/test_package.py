"""Tests for helpers.pointcloud itself: its public API and the order of its modules (no import cycles)."""

import ast
import graphlib
from pathlib import Path

from helpers import pointcloud

MODULES = Path(pointcloud.__file__).parent


def test_the_public_api_is_exported():
    for name in pointcloud.__all__:
        assert getattr(pointcloud, name) is not None, name
    for name in ("Plane", "fit_plane", "fit_graph_plane", "mean_distance", "rms_distance",
                 "smoothness", "data_folder", "ransac_plane", "PlaneResult", "required_iterations",
                 "local_optimisation", "find_planes", "candidate_planes", "hallway_names", "kinect_sigma",
                 "noise_threshold", "load_points", "locate_scan", "load_truth", "simulate", "scene", "flat_wall"):
        assert name in pointcloud.__all__, name


def test_the_modules_import_each_other_without_cycles():
    """Every module's imports of its siblings, read from the source (top level and inside functions), form
    an acyclic graph (graphlib raises CycleError otherwise); and no module defines a module-level __getattr__
    (a lazy re-export facade)."""
    graph = {}
    for path in MODULES.glob("*.py"):
        tree = ast.parse(path.read_text())
        graph[path.stem] = {node.module.rsplit(".", 1)[1] for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)
                            and (node.module or "").startswith("helpers.pointcloud.")}
        assert not any(isinstance(node, ast.FunctionDef) and node.name == "__getattr__" for node in tree.body), path
    order = list(graphlib.TopologicalSorter(graph).static_order())
    assert order.index("camera") < order.index("scenes") < order.index("files") < order.index("__main__")
