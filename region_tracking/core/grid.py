# Copyright 2026 The region_tracking Authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""
A regular grid over a bounded planar environment (the paper's "unit spaces").

Cells are indexed [row, col] = [iy, ix]; row 0 is the southernmost row (lowest y), so a
field array of shape (ny, nx) flattens row-major exactly as a nav_msgs/OccupancyGrid whose
origin is (xmin, ymin). Field values are sampled at cell centres.
"""

from __future__ import annotations

from dataclasses import dataclass
import functools
import math
import sys
from typing import Sequence

import numpy as np


@dataclass(frozen=True)
class Grid:
    """A grid of square cells of side resolution (m) over [xmin, xmax] x [ymin, ymax]."""

    xmin: float
    ymin: float
    xmax: float
    ymax: float
    resolution: float = 1.0

    def __post_init__(self) -> None:
        """Refuse bounds or resolutions that make no grid."""
        values = (self.xmin, self.ymin, self.xmax, self.ymax, self.resolution)
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f'grid bounds and resolution must be finite, got {values}')
        if self.resolution <= 0.0:
            raise ValueError(f'grid resolution must be > 0, got {self.resolution}')
        if self.xmax <= self.xmin or self.ymax <= self.ymin:
            raise ValueError('grid bounds must be [xmin, ymin, xmax, ymax] with xmax > xmin '
                             f'and ymax > ymin, got {self.bounds}')

    @classmethod
    def from_bounds(cls, bounds: Sequence[float], resolution: float = 1.0) -> 'Grid':
        """Build a grid from [xmin, ymin, xmax, ymax]."""
        if len(bounds) != 4:
            raise ValueError(f'bounds must be [xmin, ymin, xmax, ymax], got {list(bounds)}')
        xmin, ymin, xmax, ymax = (float(v) for v in bounds)
        return cls(xmin, ymin, xmax, ymax, float(resolution))

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """Return (xmin, ymin, xmax, ymax)."""
        return (self.xmin, self.ymin, self.xmax, self.ymax)

    @functools.cached_property
    def nx(self) -> int:
        """Return the number of columns (cells along x); a partial last cell counts."""
        return max(1, int(math.ceil((self.xmax - self.xmin) / self.resolution - 1e-9)))

    @functools.cached_property
    def ny(self) -> int:
        """Return the number of rows (cells along y); a partial last cell counts."""
        return max(1, int(math.ceil((self.ymax - self.ymin) / self.resolution - 1e-9)))

    @property
    def shape(self) -> tuple[int, int]:
        """Return (ny, nx), the shape of a field array."""
        return (self.ny, self.nx)

    @property
    def cell_area(self) -> float:
        """Return the area of one cell, m^2."""
        return self.resolution * self.resolution

    def xs(self) -> np.ndarray:
        """Return the x coordinates of the cell centres, shape (nx,)."""
        return self.xmin + (np.arange(self.nx) + 0.5) * self.resolution

    def ys(self) -> np.ndarray:
        """Return the y coordinates of the cell centres, shape (ny,)."""
        return self.ymin + (np.arange(self.ny) + 0.5) * self.resolution

    @functools.cached_property
    def centres_x(self) -> np.ndarray:
        """Return the x coordinates of the cell centres, shape (nx,), computed once, read only."""
        xs = self.xs()
        xs.flags.writeable = False
        return xs

    @functools.cached_property
    def centres_y(self) -> np.ndarray:
        """Return the y coordinates of the cell centres, shape (ny,), computed once, read only."""
        ys = self.ys()
        ys.flags.writeable = False
        return ys

    def zeros(self) -> np.ndarray:
        """Return a zero field of shape (ny, nx)."""
        return np.zeros(self.shape)

    def contains(self, x: float, y: float) -> bool:
        """Return True when (x, y) is finite and inside the bounds (edges included)."""
        return (math.isfinite(x) and math.isfinite(y)
                and self.xmin <= x <= self.xmax and self.ymin <= y <= self.ymax)

    def contains_points(self, xy: np.ndarray) -> np.ndarray:
        """Return a boolean mask over an (N, 2) array: finite and inside the bounds."""
        pts = np.asarray(xy, dtype=float).reshape(-1, 2)
        with np.errstate(invalid='ignore'):
            return (np.isfinite(pts).all(axis=1)
                    & (pts[:, 0] >= self.xmin) & (pts[:, 0] <= self.xmax)
                    & (pts[:, 1] >= self.ymin) & (pts[:, 1] <= self.ymax))

    def cell_of(self, x: float, y: float) -> tuple[int, int]:
        """Return the (row, col) of the cell holding (x, y), clamped into the grid."""
        col = int(math.floor((x - self.xmin) / self.resolution))
        row = int(math.floor((y - self.ymin) / self.resolution))
        return (min(max(row, 0), self.ny - 1), min(max(col, 0), self.nx - 1))

    def centre(self, row: int, col: int) -> tuple[float, float]:
        """Return the (x, y) of a cell centre, clamped inside the bounds."""
        x = self.xmin + (col + 0.5) * self.resolution
        y = self.ymin + (row + 0.5) * self.resolution
        return self.clamp(x, y)

    def clamp(self, x: float, y: float) -> tuple[float, float]:
        """Clamp a finite point into the bounds."""
        return (min(max(float(x), self.xmin), self.xmax),
                min(max(float(y), self.ymin), self.ymax))


class FieldBuffers:
    """
    Reusable field arrays of one shape, so repeated plans on a large grid do not page-fault.

    A fresh 1 km x 1 km field is 8 MB; the C library maps every such allocation anew and the
    first touch of each page costs a fault, about as much as computing the field. take()
    hands out an array of the pool that nothing else references any more (a plan that
    someone still holds keeps its arrays), else a new one (pooled while there is room).
    Its content is undefined: the caller overwrites it.
    """

    def __init__(self, shape: tuple[int, int], size: int = 12) -> None:
        """Pool at most size arrays of shape (float64)."""
        self.shape = tuple(shape)
        self.size = size
        self._arrays: list[np.ndarray] = []

    def take(self) -> np.ndarray:
        """Return an array of the pool's shape that no one else holds (content undefined)."""
        for array in self._arrays:
            # References: the pool's list, this loop's name and getrefcount's argument.
            if sys.getrefcount(array) <= 3:
                return array
        array = np.empty(self.shape)
        if len(self._arrays) < self.size:
            self._arrays.append(array)
        return array
