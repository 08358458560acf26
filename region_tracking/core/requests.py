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
Implicit help requests (after Kolling and Carpin 2006, 2007), read off the team reports.

A robot that tracks more than one target asks for help with each of them that lies farther
than ``escape`` x the sensing range from it (it cannot hold them all). The request is not a
message: every teammate in radio range reads it off the requester's team/pose and
team/targets with the same rule. Shared by the strategies that answer requests
(kolling_carpin, and horizon_cover's free robots). Pure numpy.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np


def help_requests(robot_xy: Sequence[float], targets_xy: np.ndarray, radius: float,
                  escape: float) -> np.ndarray:
    """Return the targets (K, 2) a robot tracking targets_xy asks help with (see module)."""
    pts = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
    if len(pts) < 2:
        return np.zeros((0, 2))
    d = np.hypot(*(pts - np.asarray(robot_xy, dtype=float)).T)
    return pts[d > escape * radius]


def nearest_request(me_xy: Sequence[float], requests: np.ndarray,
                    free_xy: np.ndarray) -> np.ndarray:
    """
    Return the request (2,) this robot answers, or an empty array when none.

    It answers the request nearest to it that no free teammate (free_xy (F, 2): teammates
    that track nothing) is nearer to.
    """
    reqs = np.asarray(requests, dtype=float).reshape(-1, 2)
    free = np.asarray(free_xy, dtype=float).reshape(-1, 2)
    me = np.asarray(me_xy, dtype=float)
    mine = np.hypot(*(reqs - me).T)
    for k in np.argsort(mine, kind='stable'):
        if not len(free) or np.hypot(*(free - reqs[k]).T).min() >= mine[k]:
            return reqs[k]
    return np.zeros(0)
