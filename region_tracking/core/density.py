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
Robot and target density fields, the paper's Eqs. 2-9.

A point model (a robot or a target) is a delta function (Eqs. 2, 4) or a bi-variate Gaussian
N(mu_i, Sigma_i) (Eqs. 3, 5). The region boundary R is a binary disk of radius r (Eq. 6) or a
zero-mean Gaussian N(0, sigma_R^2 I) (Eq. 7). The density D = (sum of point models) (x) R
(Eqs. 8, 9) is evaluated at the cell centres of a :class:`~region_tracking.core.grid.Grid`:

- delta (x) binary: exact, the count of points closer than r (a disk stamped per point);
- delta (x) Gaussian: exact, sum_i N(x; x_i, Sigma_R) stamped per point (separable);
- Gaussian (x) Gaussian: exact closed form, sum_i N(x; mu_i, Sigma_i + Sigma_R) stamped per
  point (separable when the covariance is diagonal);
- Gaussian (x) binary: no closed form; each Gaussian is rasterised as cell masses and the
  mass field is convolved with the sampled disk by FFT.

Gaussian stamps are truncated at `cutoff` standard deviations (default 5: the neglected tail
is below 4e-6 of the peak). :func:`direct_density` is the brute-force numerical convolution
the fast paths are checked against (tests) and timed against (benchmarks).
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Optional

import numpy as np
from region_tracking.core.grid import Grid

POINT_MODELS = ('delta', 'gaussian')
REGION_MODELS = ('binary', 'gaussian')


@dataclass(frozen=True)
class Region:
    """The region boundary R: a binary disk of radius (Eq. 6) or N(0, sigma^2 I) (Eq. 7)."""

    model: str = 'gaussian'
    radius: float = 8.0
    sigma: float = 4.0

    def __post_init__(self) -> None:
        """Refuse unknown models and non-positive sizes."""
        if self.model not in REGION_MODELS:
            raise ValueError(f'region model must be one of {list(REGION_MODELS)}, '
                             f'got {self.model!r}')
        if not (math.isfinite(self.radius) and self.radius > 0.0):
            raise ValueError(f'region radius must be finite and > 0, got {self.radius}')
        if not (math.isfinite(self.sigma) and self.sigma > 0.0):
            raise ValueError(f'region sigma must be finite and > 0, got {self.sigma}')

    def peak(self) -> float:
        """R(0): 1 for the disk, 1 / (2 pi sigma^2) for the Gaussian."""
        if self.model == 'binary':
            return 1.0
        return 1.0 / (2.0 * math.pi * self.sigma * self.sigma)

    def evaluate(self, dx: np.ndarray, dy: np.ndarray) -> np.ndarray:
        """R at the offsets (dx, dy) (broadcast together)."""
        d2 = np.asarray(dx) ** 2 + np.asarray(dy) ** 2
        if self.model == 'binary':
            return (d2 < self.radius * self.radius).astype(float)
        return self.peak() * np.exp(-0.5 * d2 / (self.sigma * self.sigma))


def _as_points(points: np.ndarray) -> np.ndarray:
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if not np.isfinite(pts).all():
        raise ValueError('density points must be finite')
    return pts


def _as_covariances(covariances: Optional[np.ndarray], count: int) -> Optional[np.ndarray]:
    if covariances is None:
        return None
    covs = np.asarray(covariances, dtype=float)
    if covs.shape == (2, 2):
        covs = np.broadcast_to(covs, (count, 2, 2))
    covs = covs.reshape(-1, 2, 2)
    if covs.shape[0] != count:
        raise ValueError(f'{covs.shape[0]} covariances for {count} points')
    if not np.isfinite(covs).all():
        raise ValueError('covariances must be finite')
    return covs


def _span(origin: float, res: float, low: float, high: float) -> tuple[int, int]:
    """Return the unclipped index range [i0, i1) of cell centres within [low, high]."""
    return (int(math.ceil((low - origin) / res - 0.5)),
            int(math.floor((high - origin) / res - 0.5)) + 1)


def _window(centres: np.ndarray, origin: float, res: float, low: float, high: float,
            size: int) -> tuple[int, int]:
    """Return the index range [i0, i1) of cell centres within [low, high]."""
    i0 = max(0, int(math.ceil((low - origin) / res - 0.5)))
    i1 = min(size, int(math.floor((high - origin) / res - 0.5)) + 1)
    return i0, i1


def density(grid: Grid, points: np.ndarray, region: Region,
            covariances: Optional[np.ndarray] = None, cutoff: float = 5.0,
            out: Optional[np.ndarray] = None) -> np.ndarray:
    """
    Return D = (sum of point models) (x) R at the cell centres, shape grid.shape.

    points is (N, 2) in the grid's frame; covariances None selects the delta model, else an
    (N, 2, 2) array (or one (2, 2) for all) selects the Gaussian model. Points outside the
    grid still contribute where their region overlaps it. out (float64, grid.shape) is
    overwritten with the result and returned, instead of a new array.
    """
    pts = _as_points(points)
    covs = _as_covariances(covariances, len(pts))
    if region.model == 'binary' and covs is not None and len(pts):
        field = _gaussian_disk(grid, pts, covs, region, cutoff)
        if out is None:
            return field
        out[...] = field
        return out
    if out is None:
        field = grid.zeros()
    else:
        field = out
        field.fill(0.0)
    if len(pts) == 0:
        return field
    xs, ys = grid.centres_x, grid.centres_y
    res = grid.resolution
    s2r = region.sigma * region.sigma
    count = len(pts)
    # Per-point parameters and windows, vectorised; the loop below only stamps.
    if region.model == 'binary':
        sxx = syy = sxy = np.zeros(count)
        reach_x = reach_y = np.full(count, float(region.radius))
    elif covs is None:
        sxx = syy = np.full(count, s2r)
        sxy = np.zeros(count)
        reach_x = reach_y = np.full(count, cutoff * region.sigma)
    else:
        sxx, syy = covs[:, 0, 0] + s2r, covs[:, 1, 1] + s2r
        sxy = 0.5 * (covs[:, 0, 1] + covs[:, 1, 0])
        reach_x, reach_y = cutoff * np.sqrt(sxx), cutoff * np.sqrt(syy)
    if region.model == 'gaussian':
        # Axis-aligned Gaussians are separable: all of them at once as one matrix product.
        separable = sxy == 0.0
        count = int(np.count_nonzero(separable))
        if count and _use_product(grid, count, reach_x, reach_y):
            if count == len(pts):
                return _separable_sum(grid, pts, sxx, syy, reach_x, reach_y, field)
            field += _separable_sum(grid, pts[separable], sxx[separable], syy[separable],
                                    reach_x[separable], reach_y[separable])
            keep = ~separable
            pts, sxx, syy, sxy = pts[keep], sxx[keep], syy[keep], sxy[keep]
            reach_x, reach_y = reach_x[keep], reach_y[keep]
    c0 = np.clip(np.ceil((pts[:, 0] - reach_x - grid.xmin) / res - 0.5), 0, grid.nx)
    c1 = np.clip(np.floor((pts[:, 0] + reach_x - grid.xmin) / res - 0.5) + 1, 0, grid.nx)
    r0 = np.clip(np.ceil((pts[:, 1] - reach_y - grid.ymin) / res - 0.5), 0, grid.ny)
    r1 = np.clip(np.floor((pts[:, 1] + reach_y - grid.ymin) / res - 0.5) + 1, 0, grid.ny)
    det = sxx * syy - sxy * sxy
    with np.errstate(divide='ignore'):
        coef = 1.0 / (2.0 * math.pi * np.sqrt(det))
    r2 = region.radius * region.radius
    rows = zip(pts[:, 0].tolist(), pts[:, 1].tolist(), c0.astype(int).tolist(),
               c1.astype(int).tolist(), r0.astype(int).tolist(), r1.astype(int).tolist(),
               sxx.tolist(), syy.tolist(), sxy.tolist(), det.tolist(), coef.tolist())
    for px, py, a0, a1, b0, b1, vxx, vyy, vxy, dt, k in rows:
        if a0 >= a1 or b0 >= b1:
            continue
        dx = xs[a0:a1] - px
        dy = ys[b0:b1] - py
        window = field[b0:b1, a0:a1]
        if region.model == 'binary':
            window += (dy * dy)[:, None] + (dx * dx)[None, :] < r2
        elif vxy == 0.0:
            gy = np.exp(dy * dy * (-0.5 / vyy))
            gy *= k
            window += gy[:, None] * np.exp(dx * dx * (-0.5 / vxx))[None, :]
        else:
            quad = ((vyy / dt) * dx[None, :] ** 2 - (2.0 * vxy / dt) * dx[None, :] * dy[:, None]
                    + (vxx / dt) * dy[:, None] ** 2)
            window += k * np.exp(-0.5 * quad)
    return field


#: Cost of one grid cell in the matrix product, relative to one cell of a stamped window.
_PRODUCT_CELL_COST = 0.1
#: Fixed cost of stamping one point (the Python loop, slicing), in stamped-window cells.
_STAMP_OVERHEAD_CELLS = 2000.0


def _use_product(grid: Grid, count: int, reach_x: np.ndarray, reach_y: np.ndarray) -> bool:
    """Return True when the matrix product is expected to beat stamping the points one by one."""
    res = grid.resolution
    stamped = float(np.sum((2.0 * reach_x / res + 1.0) * (2.0 * reach_y / res + 1.0)))
    product = _PRODUCT_CELL_COST * grid.nx * grid.ny * count
    return product < stamped + _STAMP_OVERHEAD_CELLS * count


def _separable_sum(grid: Grid, pts: np.ndarray, vxx: np.ndarray, vyy: np.ndarray,
                   reach_x: np.ndarray, reach_y: np.ndarray,
                   out: Optional[np.ndarray] = None) -> np.ndarray:
    """
    Return sum_i N(x; p_i, diag(vxx_i, vyy_i)) at the cell centres, each truncated at reach.

    The same truncated stamps as the loop in density() (cells within reach_x along x and
    reach_y along y of the point), as one product GY^T GX of the (points x rows) and
    (points x columns) factor matrices.
    """
    dx = grid.centres_x[None, :] - pts[:, 0:1]
    dx *= dx
    dy = grid.centres_y[None, :] - pts[:, 1:2]
    dy *= dy
    gx = np.exp(dx * (-0.5 / vxx)[:, None])
    gx[dx > (reach_x * reach_x)[:, None]] = 0.0
    gy = np.exp(dy * (-0.5 / vyy)[:, None])
    gy[dy > (reach_y * reach_y)[:, None]] = 0.0
    gy *= (1.0 / (2.0 * math.pi * np.sqrt(vxx * vyy)))[:, None]
    return np.matmul(gy.T, gx, out=out)


def rasterise(grid: Grid, points: np.ndarray, covariances: Optional[np.ndarray] = None,
              cutoff: float = 5.0) -> np.ndarray:
    """
    Return the point models as masses per cell (each in-grid point has mass 1).

    Delta points put their mass in the cell that holds them; Gaussian points spread it over
    the cells within cutoff sigma, proportionally to the pdf at the cell centres and
    normalised to 1 over that window (a Gaussian is never taken narrower than half a cell).
    Mass that falls outside the grid is lost.
    """
    pts = _as_points(points)
    covs = _as_covariances(covariances, len(pts))
    mass = grid.zeros()
    res = grid.resolution
    for index, (px, py) in enumerate(pts):
        if covs is None:
            if grid.contains(px, py):
                mass[grid.cell_of(px, py)] += 1.0
            continue
        cov = covs[index]
        # Never narrower than half a cell, so a point-like Gaussian still has mass.
        sxx = max(cov[0, 0], (0.5 * res) ** 2)
        syy = max(cov[1, 1], (0.5 * res) ** 2)
        sxy = 0.5 * (cov[0, 1] + cov[1, 0])
        sxy = math.copysign(min(abs(sxy), 0.99 * math.sqrt(sxx * syy)), sxy)
        reach_x, reach_y = cutoff * math.sqrt(sxx), cutoff * math.sqrt(syy)
        # The whole window, also the part off the grid, so the masses can be normalised.
        c0, c1 = _span(grid.xmin, res, px - reach_x, px + reach_x)
        r0, r1 = _span(grid.ymin, res, py - reach_y, py + reach_y)
        dx = grid.xmin + (np.arange(c0, c1) + 0.5) * res - px
        dy = grid.ymin + (np.arange(r0, r1) + 0.5) * res - py
        det = sxx * syy - sxy * sxy
        quad = (syy * dx[None, :] ** 2 - 2.0 * sxy * dx[None, :] * dy[:, None]
                + sxx * dy[:, None] ** 2) / det
        weight = np.exp(-0.5 * quad)
        total = weight.sum()
        g0, g1 = max(c0, 0), min(c1, grid.nx)
        h0, h1 = max(r0, 0), min(r1, grid.ny)
        if total <= 0.0 or g0 >= g1 or h0 >= h1:
            continue
        mass[h0:h1, g0:g1] += weight[h0 - r0:h1 - r0, g0 - c0:g1 - c0] / total
    return mass


def region_kernel(grid: Grid, region: Region, cutoff: float = 5.0) -> np.ndarray:
    """Return R sampled at whole-cell offsets, an odd square array centred on offset 0."""
    reach = region.radius if region.model == 'binary' else cutoff * region.sigma
    half = int(math.floor(reach / grid.resolution))
    offsets = np.arange(-half, half + 1) * grid.resolution
    return region.evaluate(offsets[None, :], offsets[:, None])


def load_signal():
    """
    Return scipy.signal, imported on the first call.

    Importing it costs about 0.8 s of CPU (it brings scipy.stats): every node process
    imports this module (through core.occupancy and ros.convert), few of them convolve.
    A planner calls it when it is made (core/planner.py), not at its first plan.
    """
    from scipy import signal
    return signal


def _gaussian_disk(grid: Grid, pts: np.ndarray, covs: np.ndarray, region: Region,
                   cutoff: float) -> np.ndarray:
    mass = rasterise(grid, pts, covs, cutoff)
    kernel = region_kernel(grid, region, cutoff)
    field = load_signal().fftconvolve(mass, kernel, mode='same')
    # FFT round-off leaves values ~1e-16 where the exact result is 0.
    field[field < 1e-9] = 0.0
    return field


def direct_density(grid: Grid, points: np.ndarray, region: Region,
                   covariances: Optional[np.ndarray] = None, cutoff: float = 5.0,
                   kernel_cutoff: Optional[float] = None) -> np.ndarray:
    """
    Brute-force baseline: rasterise the point models, then a direct (non-FFT) 2-D convolution.

    The Gaussian region kernel is sampled out to kernel_cutoff sigma (default: far enough
    to cover the whole grid, which makes this the plain numerical convolution integral).
    """
    mass = rasterise(grid, points, covariances, cutoff)
    if region.model == 'gaussian' and kernel_cutoff is None:
        span = max(grid.xmax - grid.xmin, grid.ymax - grid.ymin)
        kernel_cutoff = span / region.sigma + 1.0
    kernel = region_kernel(grid, region, kernel_cutoff or cutoff)
    return load_signal().convolve2d(mass, kernel, mode='same')
