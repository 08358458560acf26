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
The localizer's Extended Kalman Filter: GPS + IMU (+ wheel odometry) on a unicycle model.

The paper's robots fused a differential GPS and an IMU with an EKF. The state, in the map
frame (ENU, REP 103/105), is ``[x, y, yaw, v, yaw_rate, gyro_bias]``: position (m), heading
(rad, 0 = east, CCW positive), forward speed (m/s), yaw rate (rad/s) and the bias of the
IMU's gyro (rad/s; without it a 0.1 deg/s bias alone tilts a gyro-only heading by ~0.1 rad).
Prediction integrates a unicycle (constant speed and turn rate between measurements, white
acceleration noise, bias as a slow random walk); updates are

* GPS: position ``(east, north)`` in the map frame of an antenna at ``gps_antenna`` on the
  robot (nonlinear in yaw when off-centre), gated by the squared Mahalanobis distance
  of the innovation (chi-square, 2 degrees of freedom), so multipath jumps are rejected;
  after ``gps_reset_timeout`` seconds of nothing but rejected fixes the filter re-centres on
  GPS (it, not the GPS, is then the one that is wrong);
* IMU: yaw from the orientation (gated like GPS, 1 dof, against magnetic disturbances; after
  ``imu_reset_timeout`` seconds of rejections the heading is set to the IMU's) and/or the
  gyro's rate (yaw rate + bias, not gated);
* odometry: forward speed.

Measurements carry their own stamps. A measurement older than the filter's time (but within
``max_lag`` seconds) is inserted where it belongs and the later ones are replayed; an older
one is refused as too old. Nothing non-finite ever enters the state: bad measurements are
refused, and an update that would produce a non-finite state is undone.

The filter itself is filterpy's :class:`~filterpy.kalman.ExtendedKalmanFilter` (2.x) with
the unicycle as its state transition.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass, replace
import math
from typing import Optional, Sequence, Union

from filterpy.kalman import ExtendedKalmanFilter
import numpy as np

from region_tracking.core.ekf_config import EkfConfig
from region_tracking.core.geometry import wrap_angle, yaw_from_quaternion

#: State indices.
X, Y, YAW, V, W, BIAS = range(6)
DIM_X = 6

#: NavSatFix.position_covariance_type values (sensor_msgs/NavSatFix).
COVARIANCE_TYPE_UNKNOWN = 0
COVARIANCE_TYPE_APPROXIMATED = 1
COVARIANCE_TYPE_DIAGONAL_KNOWN = 2
COVARIANCE_TYPE_KNOWN = 3

#: Outcomes of :meth:`UnicycleEkf.process`.
ACCEPTED = 'accepted'
REJECTED = 'rejected'          # GPS fix (or IMU yaw) outside the Mahalanobis gate
RESET = 'reset'                # rejected for too long: filter re-centred on GPS (or IMU yaw)
INITIALIZED = 'initialized'    # first GPS fix: the filter starts here
WAITING = 'waiting'            # no GPS fix yet, measurement kept only as a yaw hint
TOO_OLD = 'too_old'            # older than the replay window
INVALID = 'invalid'            # non-finite or out-of-range values
RESTARTED = 'restarted'        # after a gap longer than max_gap the filter started again
DIVERGED = 'diverged'          # the update would have made the state non-finite: undone


@dataclass(frozen=True)
class GpsMeasurement:
    """A GPS position in the map frame at time t (s) with its 2x2 covariance (m^2)."""

    t: float
    east: float
    north: float
    covariance: np.ndarray


@dataclass(frozen=True)
class ImuMeasurement:
    """
    IMU data at time t (s): yaw (rad, map frame) and/or the gyro's yaw rate (rad/s).

    A None yaw (or yaw rate) means the IMU does not provide it. The yaw rate is the raw
    gyro reading: the filter estimates its bias.
    """

    t: float
    yaw: Optional[float]
    yaw_variance: float
    yaw_rate: Optional[float]
    yaw_rate_variance: float


@dataclass(frozen=True)
class SpeedMeasurement:
    """A forward speed (m/s) from wheel odometry at time t (s), with its variance."""

    t: float
    speed: float
    variance: float


Measurement = Union[GpsMeasurement, ImuMeasurement, SpeedMeasurement]


def sensor_of(measurement) -> str:
    """Return the sensor a measurement comes from: 'gps', 'imu', 'odom' (or 'other')."""
    if isinstance(measurement, GpsMeasurement):
        return 'gps'
    if isinstance(measurement, ImuMeasurement):
        return 'imu'
    return 'odom' if isinstance(measurement, SpeedMeasurement) else 'other'


def gps_covariance(covariance_type: int, covariance: Sequence[float],
                   default_stddev: float, min_variance: float = 1e-6) -> np.ndarray:
    """
    Return the 2x2 east/north covariance of a NavSatFix (row-major 3x3 ENU covariance).

    UNKNOWN uses default_stddev; APPROXIMATED and DIAGONAL_KNOWN use the diagonal; KNOWN uses
    the full east/north block. A covariance that is not finite or not positive definite falls
    back to the default too.
    """
    default = np.eye(2) * max(default_stddev ** 2, min_variance)
    if covariance_type == COVARIANCE_TYPE_UNKNOWN:
        return default
    cov = np.asarray(covariance, dtype=float).reshape(-1)
    if cov.size != 9 or not np.all(np.isfinite(cov)):
        return default
    if covariance_type in (COVARIANCE_TYPE_APPROXIMATED, COVARIANCE_TYPE_DIAGONAL_KNOWN):
        block = np.diag([cov[0], cov[4]])
    elif covariance_type == COVARIANCE_TYPE_KNOWN:
        block = np.array([[cov[0], cov[1]], [cov[3], cov[4]]])
        block = 0.5 * (block + block.T)
    else:
        return default
    if block[0, 0] <= 0.0 or block[1, 1] <= 0.0 or np.linalg.det(block) <= 0.0:
        return default
    return block + np.eye(2) * min_variance


def imu_variance(covariance: Sequence[float], default_stddev: float,
                 index: int = 8) -> Optional[float]:
    """
    Apply the sensor_msgs/Imu covariance conventions to one 3x3 covariance.

    Element 0 = -1 means the field is absent: None. All zeros means unknown: the default
    variance. Otherwise element ``index`` (8 = about z) is the variance, if finite and > 0.
    """
    # Plain floats, not numpy: nine numbers per IMU message (50 Hz or more) cost less so.
    cov = [float(v) for v in covariance]
    if len(cov) != 9:
        return None
    if cov[0] == -1.0:
        return None
    if not all(math.isfinite(v) for v in cov) or not any(cov):
        return default_stddev ** 2
    value = cov[index]
    return value if value > 0.0 else default_stddev ** 2


def imu_yaw(quaternion: Sequence[float], yaw_offset: float = 0.0,
            magnetic_declination: float = 0.0) -> Optional[float]:
    """
    Map-frame yaw of an IMU orientation (x, y, z, w); None when the quaternion is unusable.

    ``yaw = imu_yaw + yaw_offset - magnetic_declination``: yaw_offset is what must be added
    to the IMU's yaw so that it reads 0 facing east; magnetic_declination (rad, east positive,
    as charted) corrects an IMU that references magnetic rather than true north (ENU yaw
    grows counter-clockwise while declination is measured clockwise, hence the minus).
    """
    q = [float(v) for v in quaternion]
    if len(q) != 4 or not all(math.isfinite(v) for v in q):
        return None
    norm = math.sqrt(sum(v * v for v in q))
    if abs(norm - 1.0) > 0.1:
        return None
    return wrap_angle(yaw_from_quaternion(*(v / norm for v in q)) + yaw_offset
                      - magnetic_declination)


def unicycle_step(x: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """
    Propagate the state (6,) or (6, 1) by dt seconds; return (new state, Jacobian F).

    Constant speed and yaw rate over the step, position integrated at the mid-step heading.
    """
    state = np.asarray(x, dtype=float).reshape(-1)
    yaw, v, w = state[YAW], state[V], state[W]
    mid = yaw + 0.5 * w * dt
    c, s = math.cos(mid), math.sin(mid)
    out = state.copy()
    out[X] += v * c * dt
    out[Y] += v * s * dt
    out[YAW] = wrap_angle(yaw + w * dt)
    jac = np.eye(DIM_X)
    jac[X, YAW] = -v * s * dt
    jac[X, V] = c * dt
    jac[X, W] = -0.5 * v * s * dt * dt
    jac[Y, YAW] = v * c * dt
    jac[Y, V] = s * dt
    jac[Y, W] = 0.5 * v * c * dt * dt
    jac[YAW, W] = dt
    return out.reshape(np.shape(x)), jac


def process_noise(x: np.ndarray, dt: float, config: EkfConfig) -> np.ndarray:
    """
    Discrete process noise Q of one step: white accelerations, slip and bias walk.

    Continuous white-noise acceleration (the textbook CWNA model): forward and yaw
    accelerations are white with densities ``accel_stddev**2`` and ``yaw_accel_stddev**2``,
    so over dt a rate changes with variance ``q dt``, the quantity it drives with ``q dt^3 / 3``
    and the two covary by ``q dt^2 / 2``. Q of one step equals the sum of Q over sub-steps
    (to first order), so the filter's confidence does not depend on how often measurements
    arrive; the former piecewise-constant model (``q dt^2`` per step) lost process noise at
    high measurement rates.
    """
    yaw = float(np.asarray(x).reshape(-1)[YAW])
    c, s = math.cos(yaw), math.sin(yaw)
    dt = float(dt)
    qa, qw = config.accel_stddev ** 2, config.yaw_accel_stddev ** 2
    third, half = dt ** 3 / 3.0, dt * dt / 2.0
    q = np.zeros((DIM_X, DIM_X))
    q[X, X], q[X, Y], q[Y, Y] = qa * third * c * c, qa * third * c * s, qa * third * s * s
    q[Y, X] = q[X, Y]
    q[X, V] = q[V, X] = qa * half * c
    q[Y, V] = q[V, Y] = qa * half * s
    q[V, V] = qa * dt
    q[YAW, YAW] = qw * third
    q[YAW, W] = q[W, YAW] = qw * half
    q[W, W] = qw * dt
    q[X, X] += config.slip_stddev ** 2 * dt
    q[Y, Y] += config.slip_stddev ** 2 * dt
    q[BIAS, BIAS] += config.gyro_bias_walk ** 2 * dt
    return q


class _UnicycleFilter(ExtendedKalmanFilter):
    """filterpy's EKF with the unicycle as the (nonlinear) state transition."""

    def __init__(self):
        super().__init__(dim_x=DIM_X, dim_z=2)
        self.dt = 0.0

    def predict_x(self, u=0):
        """Propagate the state with the unicycle over self.dt; F is its Jacobian there."""
        self.x, self.F = unicycle_step(self.x, self.dt)


def gps_model(x: np.ndarray, antenna: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    """
    Return (h(x) (2, 1), Jacobian H (2, 6)) of a GPS antenna at antenna (x fwd, y left, m).

    The antenna sits on the robot, so what GPS sees is the base position plus the antenna
    offset turned by the heading: nonlinear in yaw unless the offset is zero.
    """
    state = np.asarray(x, dtype=float).reshape(-1)
    ax, ay = antenna
    c, s = math.cos(state[YAW]), math.sin(state[YAW])
    h = np.array([[state[X] + c * ax - s * ay], [state[Y] + s * ax + c * ay]])
    jac = np.zeros((2, DIM_X))
    jac[0, X] = jac[1, Y] = 1.0
    jac[0, YAW] = -s * ax - c * ay
    jac[1, YAW] = c * ax - s * ay
    return h, jac


def _jacobian_rows(rows: Sequence[int]):
    matrix = np.zeros((len(rows), DIM_X))
    for i, row in enumerate(rows):
        matrix[i, row] = 1.0
    return matrix


_H_YAW = _jacobian_rows([YAW])
_H_SPEED = _jacobian_rows([V])
#: The gyro reads the yaw rate plus its bias.
_H_GYRO = _jacobian_rows([W]) + _jacobian_rows([BIAS])


@dataclass
class _Snapshot:
    """The filter after a measurement: for replaying out-of-order measurements."""

    t: float
    x: np.ndarray
    P: np.ndarray
    rejected_since: dict
    measurement: Optional[Measurement]


def _finite(*values) -> bool:
    return all(math.isfinite(v) for v in values)


class UnicycleEkf:
    """
    The localizer's EKF: state [x, y, yaw, v, yaw_rate, gyro_bias] in the map frame.

    Feed measurements with :meth:`process` (any order, any mix); read the state with
    :meth:`predicted` (a prediction to a time, the filter itself is not changed), or
    :attr:`x` / :attr:`P` at :attr:`t`. The filter starts at the first GPS fix; until then
    IMU yaw is kept as the initial heading.
    """

    def __init__(self, config: EkfConfig = EkfConfig()):
        self.config = config
        self._kf = _UnicycleFilter()
        self._scratch = _UnicycleFilter()
        self.t: Optional[float] = None
        #: Time of the fix that started the filter (None before).
        self.started_at: Optional[float] = None
        #: When each gated input ('gps', 'yaw') started being rejected without a break.
        self._rejected_since: dict[str, float] = {}
        self._history: list[_Snapshot] = []
        self._yaw_hint: Optional[tuple[float, float, float]] = None
        #: How many measurements ended in each outcome (ACCEPTED, REJECTED, ...).
        self.counts: dict[str, int] = {}
        #: The same per sensor: {'gps' | 'imu' | 'odom': {outcome: count}}.
        self.sensor_counts: dict[str, dict[str, int]] = {}

    # ---------------------------------------------------------------- state access
    @property
    def initialized(self) -> bool:
        """Return True once the first GPS fix has set the position."""
        return self.t is not None

    def _time(self) -> float:
        """Return the filter's time :attr:`t` (s); only called once it is initialized."""
        assert self.t is not None, 'the filter has no time before its first GPS fix'
        return self.t

    @property
    def x(self) -> np.ndarray:
        """Return the state [x, y, yaw, v, yaw_rate, gyro_bias] at :attr:`t` (a copy, (6,))."""
        return self._kf.x.reshape(-1).copy()

    @property
    def P(self) -> np.ndarray:  # noqa: N802 - the usual name of the covariance
        """Return the 6x6 state covariance at :attr:`t` (a copy)."""
        return self._kf.P.copy()

    def predicted(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """
        Return (x (6,), P (6, 6)) predicted to time t without changing the filter.

        A t earlier than the filter's time returns the filter's current state.
        """
        if not self.initialized:
            raise RuntimeError('the filter has no state before its first GPS fix')
        kf = self._scratch
        kf.x = self._kf.x.copy()
        kf.P = self._kf.P.copy()
        self._predict(kf, min(t - self._time(), self.config.max_gap))
        return kf.x.reshape(-1).copy(), kf.P.copy()

    def reset(self) -> None:
        """Forget everything: the next GPS fix starts the filter again."""
        self.t = None
        self.started_at = None
        self._rejected_since = {}
        self._history.clear()
        self._yaw_hint = None

    # ---------------------------------------------------------------- measurements
    def process(self, measurement: Measurement) -> str:
        """
        Fuse one measurement; return the outcome (ACCEPTED, REJECTED, RESET, ...).

        Never raises on bad data: non-finite values give INVALID, stamps older than the
        replay window TOO_OLD.
        """
        outcome = self._process(measurement)
        self.counts[outcome] = self.counts.get(outcome, 0) + 1
        per = self.sensor_counts.setdefault(sensor_of(measurement), {})
        per[outcome] = per.get(outcome, 0) + 1
        return outcome

    def rejected(self, sensor: str) -> int:
        """Return how many of sensor's ('gps', 'imu', 'odom') measurements the gate rejected."""
        return self.sensor_counts.get(sensor, {}).get(REJECTED, 0)

    def _process(self, m: Measurement) -> str:
        if not self._valid(m):
            return INVALID
        if self.initialized and m.t - self._time() > self.config.max_gap:
            self.reset()
            outcome = self._initialize(m)
            return outcome if outcome == INITIALIZED else RESTARTED
        if not self.initialized:
            return self._initialize(m)
        if m.t >= self._time():
            outcome = self._apply(m)
            self._remember(m)
            return outcome
        return self._insert_late(m)

    def _valid(self, m: Measurement) -> bool:
        cfg = self.config
        if not math.isfinite(m.t):
            return False

        def variance_ok(value):
            return math.isfinite(value) and 0.0 < value <= cfg.max_variance

        if isinstance(m, GpsMeasurement):
            cov = np.asarray(m.covariance, dtype=float)
            return (_finite(m.east, m.north) and abs(m.east) <= cfg.max_position
                    and abs(m.north) <= cfg.max_position and cov.shape == (2, 2)
                    and bool(np.all(np.isfinite(cov))) and variance_ok(cov[0, 0])
                    and variance_ok(cov[1, 1]) and float(np.linalg.det(cov)) > 0.0)
        if isinstance(m, ImuMeasurement):
            if m.yaw is None and m.yaw_rate is None:
                return False
            if m.yaw is not None and not (math.isfinite(m.yaw) and variance_ok(m.yaw_variance)):
                return False
            if m.yaw_rate is not None and not (math.isfinite(m.yaw_rate)
                                               and abs(m.yaw_rate) <= cfg.max_yaw_rate
                                               and variance_ok(m.yaw_rate_variance)):
                return False
            return True
        if isinstance(m, SpeedMeasurement):
            return (math.isfinite(m.speed) and abs(m.speed) <= cfg.max_speed
                    and variance_ok(m.variance))
        return False

    def _initialize(self, m: Measurement) -> str:
        cfg = self.config
        if isinstance(m, ImuMeasurement):
            if m.yaw is not None and (self._yaw_hint is None or m.t >= self._yaw_hint[0]):
                self._yaw_hint = (m.t, m.yaw, m.yaw_variance)
            return WAITING
        if not isinstance(m, GpsMeasurement):
            return WAITING
        yaw, yaw_var = cfg.initial_yaw, cfg.initial_yaw_stddev ** 2
        if self._yaw_hint is not None and abs(m.t - self._yaw_hint[0]) <= max(cfg.max_lag, 1.0):
            yaw, yaw_var = self._yaw_hint[1], max(self._yaw_hint[2], cfg.min_variance)
        east, north = self._base_from_antenna(m.east, m.north, yaw)
        self._kf.x = np.array([[east], [north], [wrap_angle(yaw)], [0.0], [0.0], [0.0]])
        P = np.zeros((DIM_X, DIM_X))
        P[:2, :2] = np.asarray(m.covariance, dtype=float)
        P[YAW, YAW] = yaw_var
        P[V, V] = cfg.initial_speed_stddev ** 2
        P[W, W] = cfg.initial_yaw_rate_stddev ** 2
        P[BIAS, BIAS] = cfg.initial_gyro_bias_stddev ** 2
        self._kf.P = P
        self.t = m.t
        self.started_at = m.t
        self._rejected_since = {}
        self._history = []
        self._remember(None)
        return INITIALIZED

    def _base_from_antenna(self, east: float, north: float, yaw: float) -> tuple[float, float]:
        ax, ay = self.config.gps_antenna
        c, s = math.cos(yaw), math.sin(yaw)
        return east - (c * ax - s * ay), north - (s * ax + c * ay)

    def _insert_late(self, m: Measurement) -> str:
        if not self._history or m.t < self._history[0].t:
            return TOO_OLD
        times = [snap.t for snap in self._history]
        index = bisect.bisect_right(times, m.t) - 1
        base = self._history[index]
        later = [snap.measurement for snap in self._history[index + 1:]]
        del self._history[index + 1:]
        self._restore(base)
        outcome = self._apply(m)
        self._remember(m)
        for other in later:
            if other is not None:
                self._apply(other)
                self._remember(other)
        return outcome

    def _restore(self, snap: _Snapshot) -> None:
        self._kf.x = snap.x.copy()
        self._kf.P = snap.P.copy()
        self.t = snap.t
        self._rejected_since = dict(snap.rejected_since)

    def _remember(self, m: Optional[Measurement]) -> None:
        now = self._time()
        self._history.append(_Snapshot(now, self._kf.x.copy(), self._kf.P.copy(),
                                       dict(self._rejected_since), m))
        cutoff = now - self.config.max_lag
        # keep the newest snapshot at or before the cutoff as the replay base
        drop = 0
        while drop + 1 < len(self._history) and self._history[drop + 1].t <= cutoff:
            drop += 1
        if drop:
            del self._history[:drop]

    def _apply(self, m: Measurement) -> str:
        """Predict to m.t, then update with m; undo the whole step if it went non-finite."""
        saved_x, saved_p = self._kf.x.copy(), self._kf.P.copy()
        saved_t, saved_rejected = self.t, dict(self._rejected_since)
        self._predict(self._kf, m.t - self._time())
        self.t = m.t
        if isinstance(m, GpsMeasurement):
            outcome = self._update_gps(m)
        elif isinstance(m, ImuMeasurement):
            outcome = self._update_imu(m)
        else:
            outcome = self._update_speed(m)
        if not (np.isfinite(self._kf.x).all() and np.isfinite(self._kf.P).all()):
            self._kf.x, self._kf.P = saved_x, saved_p
            self.t, self._rejected_since = saved_t, saved_rejected
            return DIVERGED
        return outcome

    def _predict(self, kf: _UnicycleFilter, dt: float) -> None:
        if dt <= 0.0:
            return
        steps = max(1, int(math.ceil(dt / self.config.max_step)))
        kf.dt = dt / steps
        for _ in range(steps):
            kf.Q = process_noise(kf.x, kf.dt, self.config)
            kf.predict()    # predict_x sets F before filterpy uses it on P
        self._condition(kf)

    def _condition(self, kf: _UnicycleFilter) -> None:
        kf.x[YAW, 0] = wrap_angle(float(kf.x[YAW, 0]))
        kf.P = 0.5 * (kf.P + kf.P.T)

    def _update(self, z: np.ndarray, H: np.ndarray, R: np.ndarray,  # noqa: N803
                angle_rows: Sequence[int] = (), hx=None) -> None:
        def residual(a, b):
            r = a - b
            for i in angle_rows:
                r[i, 0] = wrap_angle(float(r[i, 0]))
            return r

        self._kf.update(z.reshape(-1, 1), lambda _x: H, hx or (lambda x: H @ x), R=R,
                        residual=residual)
        self._condition(self._kf)

    def _update_gps(self, m: GpsMeasurement) -> str:
        cfg = self.config
        z = np.array([[m.east], [m.north]])
        R = np.asarray(m.covariance, dtype=float) + np.eye(2) * cfg.min_variance
        h, H = gps_model(self._kf.x, cfg.gps_antenna)
        if cfg.gps_gate > 0.0:
            innovation = z - h
            S = H @ self._kf.P @ H.T + R
            d2 = float((innovation.T @ np.linalg.solve(S, innovation))[0, 0])
            if not math.isfinite(d2) or d2 > cfg.gps_gate:
                since = self._rejected_since.setdefault('gps', m.t)
                if m.t - since < cfg.gps_reset_timeout:
                    return REJECTED
                self._recentre(z, R)
                return RESET
        self._rejected_since.pop('gps', None)
        self._update(z, H, R, hx=lambda x: gps_model(x, cfg.gps_antenna)[0])
        return ACCEPTED

    def _recentre(self, z: np.ndarray, R: np.ndarray) -> None:  # noqa: N803
        """Put the position at the GPS fix, forgetting its correlations with the rest."""
        self._kf.x[X, 0], self._kf.x[Y, 0] = self._base_from_antenna(
            float(z[0, 0]), float(z[1, 0]), float(self._kf.x[YAW, 0]))
        P = self._kf.P.copy()
        P[[X, Y], :] = 0.0
        P[:, [X, Y]] = 0.0
        P[:2, :2] = R
        self._kf.P = P
        self._rejected_since.pop('gps', None)

    def _gate_yaw(self, m: ImuMeasurement) -> str:
        """Return ACCEPTED, REJECTED or RESET (heading set to the IMU's) for m's yaw."""
        assert m.yaw is not None, 'only an IMU measurement with a yaw is gated'
        cfg = self.config
        variance = max(m.yaw_variance, cfg.min_variance)
        innovation = wrap_angle(m.yaw - float(self._kf.x[YAW, 0]))
        d2 = innovation * innovation / (float(self._kf.P[YAW, YAW]) + variance)
        if cfg.imu_yaw_gate <= 0.0 or d2 <= cfg.imu_yaw_gate:
            self._rejected_since.pop('yaw', None)
            return ACCEPTED
        since = self._rejected_since.setdefault('yaw', m.t)
        if m.t - since < cfg.imu_reset_timeout:
            return REJECTED
        self._kf.x[YAW, 0] = wrap_angle(m.yaw)
        P = self._kf.P.copy()
        P[YAW, :] = 0.0
        P[:, YAW] = 0.0
        P[YAW, YAW] = variance
        self._kf.P = P
        self._rejected_since.pop('yaw', None)
        return RESET

    def _update_imu(self, m: ImuMeasurement) -> str:
        floor = self.config.min_variance
        values: list[float] = []
        rows: list[np.ndarray] = []
        variances: list[float] = []
        angles: list[int] = []
        outcome = ACCEPTED
        if m.yaw is not None:
            outcome = self._gate_yaw(m)
        if m.yaw is not None and outcome == ACCEPTED:
            angles.append(len(values))
            values.append(wrap_angle(m.yaw))
            rows.append(_H_YAW)
            variances.append(max(m.yaw_variance, floor))
        if m.yaw_rate is not None:
            values.append(m.yaw_rate)
            rows.append(_H_GYRO)
            variances.append(max(m.yaw_rate_variance, floor))
        if values:
            self._update(np.array(values), np.vstack(rows), np.diag(variances), angles)
        return outcome

    def _update_speed(self, m: SpeedMeasurement) -> str:
        R = np.array([[max(m.variance, self.config.min_variance)]])
        self._update(np.array([m.speed]), _H_SPEED, R)
        return ACCEPTED

    def configure(self, **changes) -> None:
        """Replace some settings (names of :class:`EkfConfig`); the state is kept."""
        self.config = replace(self.config, **changes)
