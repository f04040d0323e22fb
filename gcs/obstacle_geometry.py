"""Obstacles as the metrics see them: their threat cylinders over a flight's ticks and the
distance to their surfaces (the scenario's truth, not what the GCS knows)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class ObstacleTrack(NamedTuple):
    """One obstacle over the ticks ``t``: axis (m, local), threat radius and top (m), the
    distance aircraft must keep from its surface (m), and whether it moves."""

    x_m: np.ndarray
    y_m: np.ndarray
    radius_m: float
    top_m: float
    safe_m: float
    moving: bool


def obstacle_tracks(scenario, t: np.ndarray) -> list[ObstacleTrack]:
    """Every obstacle of ``scenario`` at the ticks ``t`` (s): static ones first, then the moving,
    in file order (the metrics' numbering 1, 2, ...; docs/missions.md)."""
    out = [ObstacleTrack(np.full_like(t, o.x_m), np.full_like(t, o.y_m), o.threat_radius_m,
                         o.height_m, o.safe_distance_m, False) for o in scenario.static_obstacles]
    out += [ObstacleTrack(o.x_m + o.vx_m_s * t, o.y_m + o.vy_m_s * t, o.radius_m, o.height_m,
                          o.safe_distance_m, True) for o in scenario.moving_obstacles]
    return out


def cylinder_distance(x, y, h, cx, cy, radius_m: float, top_m: float):
    """Distance (m) from points to a ground-to-top cylinder's surface (negative inside)."""
    d_axis = np.hypot(np.subtract(x, cx), np.subtract(y, cy)) - radius_m
    above = np.subtract(h, top_m)
    return np.where(above <= 0.0, d_axis, np.hypot(np.maximum(d_axis, 0.0), above))


__all__ = ["ObstacleTrack", "cylinder_distance", "obstacle_tracks"]
