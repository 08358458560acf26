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
WGS84 <-> local ENU (the map frame) around a datum, with pymap3d.

The map frame is east-north-up at the datum (REP 103/105): x east, y north, z up, metres.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import pymap3d


@dataclass(frozen=True)
class Datum:
    """Origin of the map frame: WGS84 latitude, longitude (deg) and ellipsoid altitude (m)."""

    latitude: float
    longitude: float
    altitude: float = 0.0

    def __post_init__(self):
        """Refuse a datum that is not a valid WGS84 position."""
        if not (math.isfinite(self.latitude) and -90.0 <= self.latitude <= 90.0):
            raise ValueError(f'datum latitude must be in [-90, 90], got {self.latitude!r}')
        if not (math.isfinite(self.longitude) and -180.0 <= self.longitude <= 180.0):
            raise ValueError(f'datum longitude must be in [-180, 180], got {self.longitude!r}')
        if not math.isfinite(self.altitude):
            raise ValueError(f'datum altitude must be finite, got {self.altitude!r}')


def enu_from_geodetic(datum: Datum, latitude: float, longitude: float,
                      altitude: float = math.nan) -> tuple[float, float, float]:
    """
    Return (east, north, up) in metres of a WGS84 position relative to datum.

    A NaN altitude (NavSatFix allows it) is taken as the datum's altitude, so up is 0.
    """
    if not math.isfinite(altitude):
        altitude = datum.altitude
    east, north, up = pymap3d.geodetic2enu(latitude, longitude, altitude, datum.latitude,
                                           datum.longitude, datum.altitude)
    return float(east), float(north), float(up)


def geodetic_from_enu(datum: Datum, east: float, north: float,
                      up: float = 0.0) -> tuple[float, float, float]:
    """Return (latitude, longitude, altitude) of a local ENU position relative to datum."""
    lat, lon, alt = pymap3d.enu2geodetic(east, north, up, datum.latitude, datum.longitude,
                                         datum.altitude)
    return float(lat), float(lon), float(alt)
