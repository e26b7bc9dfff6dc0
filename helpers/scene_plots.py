"""Moved to :mod:`helpers.pointcloud.scene_plots` (problem 4's figures sit with problem 4's helpers); this name
stays only until :mod:`helpers.plane_plots` imports the new one."""

from helpers.pointcloud.scene_plots import VIEW_LABELS, frame_3d, scatter_3d, view_coordinates  # noqa: F401
