"""How the tool point moves: straight legs at a set top speed and acceleration, from rest to rest.

A straight move (CRCL MoveStraight true) is one leg. The twin has no arm, so a joint move is
stood in for by a path over the cell: up to a travel height, across, and down, each a straight
leg.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Vec = NDArray[np.float64]


@dataclass(frozen=True)
class Leg:
    """A straight leg from `start` to `end` (points), with a trapezoidal speed profile: up to
    `speed` at `acceleration`, and down again to rest at the end."""

    start: Vec
    end: Vec
    speed: float
    acceleration: float

    @property
    def length(self) -> float:
        return float(np.linalg.norm(self.end - self.start))

    def profile(self, dt: float) -> tuple[Vec, Vec]:
        """Distance along the leg and acceleration along it, every `dt` seconds until it ends
        (the last sample at the end)."""
        length, a = self.length, self.acceleration
        top = min(self.speed, math.sqrt(length * a))
        if top == 0.0:
            return np.zeros(1), np.zeros(1)
        ramp = top / a
        total = 2.0 * ramp + (length - top * ramp) / top
        t = np.minimum(np.arange(1, max(1, math.ceil(total / dt)) + 1) * dt, total)
        left = total - t
        distance = np.where(t < ramp, 0.5 * a * t * t, np.where(
            left < ramp, length - 0.5 * a * left * left, 0.5 * a * ramp * ramp + top * (t - ramp)))
        along = np.where(t < ramp, a, np.where(left < ramp, -a, 0.0))
        return distance, along


def path(start: Vec, end: Vec, straight: bool, travel: float) -> list[tuple[Vec, Vec]]:
    """The legs (start, end) of a move: one for a straight move; up to `travel`, across and down
    for a joint move (legs of no length left out)."""
    if straight:
        points = [start, end]
    else:
        up = max(travel, float(start[2]), float(end[2]))
        points = [start, np.array([start[0], start[1], up]), np.array([end[0], end[1], up]), end]
    return [(a, b) for a, b in itertools.pairwise(points)
            if float(np.linalg.norm(b - a)) > 1e-9]


def samples(legs: list[Leg], dt: float) -> Iterator[tuple[Vec, Vec, float]]:
    """The tool point every `dt` seconds along `legs`: (point, acceleration, share of the whole
    path's length done), ending exactly at the last leg's end."""
    total = sum(leg.length for leg in legs) or 1.0
    done = 0.0
    for leg in legs:
        length = leg.length
        direction = (leg.end - leg.start) / length if length > 0.0 else np.zeros(3)
        distance, along = leg.profile(dt)
        points = leg.start + np.outer(distance, direction)
        accelerations = np.outer(along, direction)
        shares = (done + distance) / total
        for k in range(len(distance)):
            yield points[k], accelerations[k], float(shares[k])
        done += length
