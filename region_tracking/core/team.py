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
What one robot knows about its team: every robot's latest pose and tracked targets.

The robot itself is one entry of its own TeamState (under its own name). Entries carry the
stamp they were reported with; an entry older than peer_timeout counts as absent and
:meth:`TeamState.expire` forgets it. :meth:`TeamState.view` gives the planner's picture for
one robot at one time: the robots in radio range (comm_range from its own pose, -1 =
unlimited) with a fresh pose, and their targets with duplicates merged (targets reported by
different robots closer than merge_radius count once, at their mean). A teammate whose pose
is unknown or stale contributes nothing (its range cannot be checked).

A report stamped more than peer_timeout after `now` also counts as stale (the clock jumped
back, e.g. a restarted simulation), so nothing lingers after a clock reset.

Inputs are checked: NaN or infinite values, malformed arrays, covariances that are not
symmetric positive semi-definite, and (when bounds are given) positions outside the bounds are
refused; nothing unchecked reaches the planner.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
from typing import Optional, Sequence

import numpy as np
from region_tracking.core.geometry import Pose2D
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree


@dataclass
class TeamEntry:
    """One robot's latest report: pose (+ xy covariance) and targets, each with its stamp."""

    pose: Optional[Pose2D] = None
    covariance_xy: Optional[np.ndarray] = None
    pose_stamp: float = -math.inf
    targets_xy: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    targets_stamp: float = -math.inf
    #: The bounds targets_xy was cut to when stored (None: not cut).
    targets_bounds: Optional[tuple] = None


@dataclass
class TeamView:
    """The team as one robot sees it at one time (robots sorted by name, self included)."""

    self_name: str
    names: list
    positions: np.ndarray          # (K, 2)
    covariances: list              # K entries: (2, 2) array or None
    targets_xy: np.ndarray         # (M, 2), merged across robots
    own_targets_xy: np.ndarray     # (m, 2), the targets self_name itself reports

    @property
    def self_index(self) -> int:
        """Index of self_name in names."""
        return self.names.index(self.self_name)


def _finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


def valid_covariance(cov: np.ndarray) -> bool:
    """Return True for a finite, symmetric, positive semi-definite 2x2 matrix."""
    cov = np.asarray(cov, dtype=float)
    if cov.shape != (2, 2) or not np.isfinite(cov).all():
        return False
    if abs(cov[0, 1] - cov[1, 0]) > 1e-9 * max(1.0, abs(cov[0, 1])):
        return False
    return bool(cov[0, 0] >= 0.0 and cov[1, 1] >= 0.0
                and cov[0, 0] * cov[1, 1] - cov[0, 1] * cov[1, 0] >= -1e-12)


#: Up to this many reported points, merge_targets links them through a dense distance matrix
#: (a team's few dozen targets: ~10x cheaper than a k-d tree and a sparse graph, the same
#: groups); above it, the k-d tree's pairs and scipy's connected components.
DENSE_MERGE_MAX = 256


def _linked_components(pts: np.ndarray, owner: np.ndarray,
                       radius: float) -> Optional[tuple[int, np.ndarray]]:
    """
    Return (count, labels) of the groups of points linked within radius, or None (no link).

    Two points are linked when they belong to different owners and lie at most radius apart
    (squared distance <= radius**2, as scipy's k-d tree compares); groups are the connected
    components of that graph. Only which points share a label is meant: the numbering is
    arbitrary.
    """
    n = len(pts)
    if n <= DENSE_MERGE_MAX:
        dx = pts[:, 0, None] - pts[None, :, 0]
        dy = pts[:, 1, None] - pts[None, :, 1]
        linked = (dx * dx + dy * dy <= radius * radius) & (owner[:, None] != owner[None, :])
        if not linked.any():
            return None
        linked[np.diag_indices(n)] = True
        labels = np.arange(n)
        while True:          # each point takes its group's smallest index
            lowest = np.where(linked, labels[None, :], n).min(axis=1)
            if np.array_equal(lowest, labels):
                break
            labels = lowest
        _, labels = np.unique(labels, return_inverse=True)
        return int(labels.max()) + 1, labels
    pairs = cKDTree(pts).query_pairs(radius, output_type='ndarray')
    pairs = pairs[owner[pairs[:, 0]] != owner[pairs[:, 1]]] if len(pairs) else pairs
    if len(pairs) == 0:
        return None
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    return connected_components(graph, directed=False)


def merge_targets(groups: Sequence[np.ndarray], merge_radius: float) -> np.ndarray:
    """
    Merge targets reported by different robots that lie within merge_radius of each other.

    groups holds one (N_i, 2) array per robot. Points of different robots closer than
    merge_radius are linked; each connected group becomes its mean. Points from the same robot
    are never merged with each other directly. The result is sorted (x, then y), so it does
    not depend on the order of the groups.
    """
    arrays = [np.asarray(g, dtype=float).reshape(-1, 2) for g in groups]
    if not arrays:
        return np.zeros((0, 2))
    pts = np.concatenate(arrays)
    if len(pts) == 0:
        return np.zeros((0, 2))
    owner = np.concatenate([np.full(len(a), i) for i, a in enumerate(arrays)])
    components = (_linked_components(pts, owner, merge_radius)
                  if merge_radius > 0.0 and len(arrays) > 1 else None)
    if components is None:
        merged = pts
    else:
        count, labels = components
        # Sum each group's members in (x, y) order, so the mean is bit-for-bit the same
        # whatever order the groups came in.
        order = np.lexsort((pts[:, 1], pts[:, 0], labels))
        labels, ordered = labels[order], pts[order]
        sizes = np.bincount(labels, minlength=count)
        merged = np.stack([np.bincount(labels, ordered[:, 0], minlength=count) / sizes,
                           np.bincount(labels, ordered[:, 1], minlength=count) / sizes],
                          axis=1)
    order = np.lexsort((merged[:, 1], merged[:, 0]))
    return merged[order]


class TeamState:
    """The latest pose and targets of every robot of the team (this robot included)."""

    def __init__(self, peer_timeout: float = 3.0, merge_radius: float = 1.0,
                 comm_range: float = -1.0,
                 bounds: Optional[Sequence[float]] = None) -> None:
        """Keep entries for peer_timeout s; merge within merge_radius m; radio comm_range m."""
        if not (_finite(peer_timeout) and peer_timeout > 0.0):
            raise ValueError(f'peer_timeout must be finite and > 0, got {peer_timeout}')
        if not (_finite(merge_radius) and merge_radius >= 0.0):
            raise ValueError(f'merge_radius must be finite and >= 0, got {merge_radius}')
        if not (_finite(comm_range) and (comm_range > 0.0 or comm_range == -1.0)):
            raise ValueError(f'comm_range must be > 0 or -1 (unlimited), got {comm_range}')
        self.peer_timeout = float(peer_timeout)
        self.merge_radius = float(merge_radius)
        self.comm_range = float(comm_range)
        self.bounds = None if bounds is None else tuple(float(v) for v in bounds)
        self.entries: dict[str, TeamEntry] = {}
        #: Targets dropped (outside the bounds) by the last accepted update_targets call.
        self.last_dropped = 0

    def _inside(self, x: float, y: float) -> bool:
        if self.bounds is None:
            return True
        xmin, ymin, xmax, ymax = self.bounds
        return xmin <= x <= xmax and ymin <= y <= ymax

    def names(self) -> list[str]:
        """Names with any entry, sorted."""
        return sorted(self.entries)

    def update_pose(self, name: str, pose: Pose2D, covariance_xy: Optional[np.ndarray],
                    stamp: float) -> bool:
        """Store name's pose; False (and nothing stored) if it is not finite or out of bounds."""
        if not name or not _finite(stamp) or not pose.is_finite():
            return False
        if not self._inside(pose.x, pose.y):
            return False
        cov = None
        if covariance_xy is not None:
            cov = np.array(covariance_xy, dtype=float)
            if not valid_covariance(cov):
                return False
            cov = 0.5 * (cov + cov.T)
        entry = self.entries.setdefault(name, TeamEntry())
        entry.pose, entry.covariance_xy, entry.pose_stamp = pose, cov, float(stamp)
        return True

    def update_targets(self, name: str, targets_xy: np.ndarray, stamp: float) -> bool:
        """
        Store the targets name tracks now, (N, 2) in the map frame (N may be 0).

        A message with a non-finite value or the wrong shape is refused whole (False);
        targets outside the bounds are dropped one by one (counted in last_dropped).
        """
        if not name or not _finite(stamp):
            return False
        try:
            pts = np.array(targets_xy, dtype=float)
        except (TypeError, ValueError):
            return False
        if pts.size == 0:
            pts = np.zeros((0, 2))
        if pts.ndim != 2 or pts.shape[1] != 2 or not np.isfinite(pts).all():
            return False
        if self.bounds is not None and len(pts):
            xmin, ymin, xmax, ymax = self.bounds
            keep = ((pts[:, 0] >= xmin) & (pts[:, 0] <= xmax)
                    & (pts[:, 1] >= ymin) & (pts[:, 1] <= ymax))
            self.last_dropped = int((~keep).sum())
            pts = pts[keep]
        else:
            self.last_dropped = 0
        entry = self.entries.setdefault(name, TeamEntry())
        entry.targets_xy, entry.targets_stamp = pts, float(stamp)
        entry.targets_bounds = self.bounds
        return True

    def forget(self, name: str) -> None:
        """Drop everything known about name."""
        self.entries.pop(name, None)

    def _fresh(self, stamp: float, now: float) -> bool:
        # A report more than peer_timeout in the future is stale too: the clock jumped back
        # (a restarted simulation with use_sim_time), so it cannot be trusted to be current.
        return abs(now - stamp) <= self.peer_timeout

    def expire(self, now: float) -> list[str]:
        """Drop parts older than peer_timeout at now; return the names forgotten entirely."""
        gone = []
        for name in sorted(self.entries):
            entry = self.entries[name]
            if entry.pose is not None and not self._fresh(entry.pose_stamp, now):
                entry.pose, entry.covariance_xy, entry.pose_stamp = None, None, -math.inf
            if entry.targets_stamp > -math.inf and not self._fresh(entry.targets_stamp, now):
                entry.targets_xy, entry.targets_stamp = np.zeros((0, 2)), -math.inf
            if entry.pose is None and entry.targets_stamp == -math.inf:
                del self.entries[name]
                gone.append(name)
        return gone

    def pose_of(self, name: str, now: float) -> Optional[Pose2D]:
        """Return name's pose if known and fresh at now, else None."""
        entry = self.entries.get(name)
        if entry is None or entry.pose is None or not self._fresh(entry.pose_stamp, now):
            return None
        return entry.pose

    def targets_of(self, name: str, now: float) -> np.ndarray:
        """Return the targets name reports, if fresh at now (else an empty (0, 2) array)."""
        entry = self.entries.get(name)
        if entry is None or not self._fresh(entry.targets_stamp, now):
            return np.zeros((0, 2))
        return entry.targets_xy.copy()

    def in_range(self, self_name: str, now: float) -> list[str]:
        """Names with a fresh pose within comm_range of self_name (self first, then sorted)."""
        me = self.pose_of(self_name, now)
        if me is None:
            return []
        names = [self_name]
        for name in sorted(self.entries):
            if name == self_name:
                continue
            pose = self.pose_of(name, now)
            if pose is None:
                continue
            if self.comm_range < 0.0 or math.hypot(pose.x - me.x,
                                                   pose.y - me.y) <= self.comm_range:
                names.append(name)
        return names

    def _in_bounds(self, xy: np.ndarray) -> np.ndarray:
        if self.bounds is None or len(xy) == 0:
            return xy
        xmin, ymin, xmax, ymax = self.bounds
        keep = ((xy[:, 0] >= xmin) & (xy[:, 0] <= xmax)
                & (xy[:, 1] >= ymin) & (xy[:, 1] <= ymax))
        return xy[keep]

    def view(self, self_name: str, now: float) -> TeamView:
        """
        Return the team as self_name sees it at now (raises LookupError without its pose).

        With bounds, teammates and targets outside them are left out (entries stored before
        the bounds were set included); self_name itself always counts.
        """
        names = self.in_range(self_name, now)
        if not names:
            raise LookupError(f'no fresh pose of {self_name!r}: cannot plan')
        # in_range() returns only names with a pose: mypy cannot see that (union-attr)
        names = sorted(n for n in names
                       if n == self_name or self._inside(
                           self.entries[n].pose.x,  # type: ignore[union-attr]
                           self.entries[n].pose.y))  # type: ignore[union-attr]
        positions = np.array([[self.entries[n].pose.x,  # type: ignore[union-attr]
                               self.entries[n].pose.y]  # type: ignore[union-attr]
                              for n in names])
        covariances = [self.entries[n].covariance_xy for n in names]
        targets = merge_targets([self._targets_in_bounds(n, now) for n in names],
                                self.merge_radius)
        return TeamView(self_name, names, positions, covariances, targets,
                        self._targets_in_bounds(self_name, now))

    def _targets_in_bounds(self, name: str, now: float) -> np.ndarray:
        """Return targets_of(name, now) within the bounds (cut again only if stored uncut)."""
        targets = self.targets_of(name, now)
        entry = self.entries.get(name)
        if entry is not None and entry.targets_bounds == self.bounds:
            return targets           # stored under these bounds: already inside them
        return self._in_bounds(targets)
