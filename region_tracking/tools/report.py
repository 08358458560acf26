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
Draw what happened in a recorded team run: PNG figures plus one index.html that collects them.

    python -m region_tracking.tools.report BAG [-o OUT_DIR] [--snapshots 4]

Reads the bag with rosbags (no ROS needed) and draws
  - trajectories.png: every robot's path (team/pose, else odometry/filtered), its goals
    (goal_pose), the targets it reported (team/targets) and the true target paths (/sim/targets);
  - observation.png: the Observation over time (/sim/observation) and how many targets each
    robot reported tracking;
  - urgency_NN.png: snapshots of each robot's urgency grid (planner/urgency) with the robots,
    targets and goals of that moment drawn on top, so one sees why a robot went where it went.
Anything missing from the bag is left out of the page and named in it.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass, field
import html
import math
import os
import sys
from typing import Optional

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from rosbags.rosbag2 import Reader  # noqa: E402
from rosbags.typesys import get_typestore, Stores  # noqa: E402

ROBOT_SUFFIXES = {
    'team/pose': 'pose', 'odometry/filtered': 'odom', 'goal_pose': 'goal',
    'team/targets': 'tracked', 'planner/urgency': 'urgency',
}
COLOURS = tuple(plt.get_cmap('tab10')(i) for i in range(10))


@dataclass
class UrgencyGrid:
    """One planner/urgency OccupancyGrid: values 0..100 (NaN where unknown) and placement."""

    stamp: float
    values: np.ndarray
    origin: tuple[float, float]
    resolution: float

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """Return (left, right, bottom, top) in map metres, for imshow."""
        ny, nx = self.values.shape
        x0, y0 = self.origin
        return (x0, x0 + nx * self.resolution, y0, y0 + ny * self.resolution)


@dataclass
class RobotTrack:
    """What one robot (namespace) published: times in s from the bag start, map metres."""

    name: str
    pose: list = field(default_factory=list)       # (t, x, y) from team/pose
    odom: list = field(default_factory=list)       # (t, x, y) from odometry/filtered
    goal: list = field(default_factory=list)       # (t, x, y)
    tracked: list = field(default_factory=list)    # (t, (K, 2) array)
    urgency: list = field(default_factory=list)    # UrgencyGrid

    @property
    def path(self) -> np.ndarray:
        """Return the (K, 3) [t, x, y] path: team/pose if any, else odometry/filtered."""
        rows = self.pose or self.odom
        return np.array(rows, dtype=float).reshape(-1, 3)

    def position_at(self, t: float) -> Optional[tuple[float, float]]:
        """Return the last known position at time t, or None before the first one."""
        return _last_before(self.path, t)

    def goal_at(self, t: float) -> Optional[tuple[float, float]]:
        """Return the goal in force at time t, or None before the first goal."""
        return _last_before(np.array(self.goal, dtype=float).reshape(-1, 3), t)


@dataclass
class TeamRun:
    """Everything the report draws, read from one bag."""

    path: str
    duration: float = 0.0
    robots: dict = field(default_factory=dict)            # name -> RobotTrack
    truth_targets: list = field(default_factory=list)     # (t, (N, 2) array)
    truth_robots: list = field(default_factory=list)      # (t, (M, 2) array)
    observation: list = field(default_factory=list)       # (t, percent)
    counts: dict = field(default_factory=dict)            # topic -> messages
    types: dict = field(default_factory=dict)             # topic -> type
    ignored: list = field(default_factory=list)           # topics not drawn

    def targets_at(self, t: float) -> Optional[np.ndarray]:
        """Return the true target positions last published at or before t."""
        best = None
        for stamp, xy in self.truth_targets:
            if stamp > t:
                break
            best = xy
        return best


def _last_before(rows: np.ndarray, t: float) -> Optional[tuple[float, float]]:
    if len(rows) == 0 or rows[0, 0] > t:
        return None
    i = int(np.searchsorted(rows[:, 0], t, side='right')) - 1
    return float(rows[i, 1]), float(rows[i, 2])


def _finite_xy(points) -> np.ndarray:
    xy = np.array([[p.position.x, p.position.y] for p in points], dtype=float).reshape(-1, 2)
    return xy[np.all(np.isfinite(xy), axis=1)]


def _split(topic: str) -> tuple[Optional[str], Optional[str]]:
    """Split '/robot1/team/pose' into ('robot1', 'pose'); (None, None) if not a robot topic."""
    for suffix, kind in ROBOT_SUFFIXES.items():
        if topic.endswith('/' + suffix):
            name = topic[:-len(suffix) - 1].strip('/')
            if name:
                return name, kind
    return None, None


def load_run(path: str) -> TeamRun:
    """Read a rosbag2 directory (MCAP or sqlite3) into a :class:`TeamRun`."""
    store = get_typestore(Stores.ROS2_JAZZY)
    run = TeamRun(path=path)
    with Reader(path) as reader:
        run.types = {c.topic: c.msgtype for c in reader.connections}
        if reader.message_count == 0:
            return run
        start = reader.start_time
        run.duration = max(0.0, (reader.end_time - start) * 1e-9)
        for connection, stamp, raw in reader.messages():
            topic, msgtype = connection.topic, connection.msgtype
            run.counts[topic] = run.counts.get(topic, 0) + 1
            t = (stamp - start) * 1e-9
            try:
                msg = store.deserialize_cdr(raw, msgtype)
            except Exception:  # noqa: B902 - a garbled record is skipped, not fatal
                continue
            _add(run, topic, msgtype, t, msg)
    drawn = {'/sim/targets', '/sim/robots', '/sim/observation'}
    run.ignored = sorted(t for t in run.types if t not in drawn and _split(t)[0] is None)
    return run


def _add(run: TeamRun, topic: str, msgtype: str, t: float, msg) -> None:
    """File one deserialised message under the right series."""
    if topic == '/sim/observation' and msgtype == 'std_msgs/msg/Float64':
        if math.isfinite(msg.data):
            run.observation.append((t, float(msg.data)))
        return
    if topic in ('/sim/targets', '/sim/robots') and msgtype == 'geometry_msgs/msg/PoseArray':
        (run.truth_targets if topic == '/sim/targets' else run.truth_robots).append(
            (t, _finite_xy(msg.poses)))
        return
    name, kind = _split(topic)
    if name is None:
        return
    robot = run.robots.setdefault(name, RobotTrack(name))
    if kind == 'pose' and msgtype == 'geometry_msgs/msg/PoseWithCovarianceStamped':
        p = msg.pose.pose.position
        if math.isfinite(p.x) and math.isfinite(p.y):
            robot.pose.append((t, p.x, p.y))
    elif kind == 'odom' and msgtype == 'nav_msgs/msg/Odometry':
        p = msg.pose.pose.position
        if math.isfinite(p.x) and math.isfinite(p.y):
            robot.odom.append((t, p.x, p.y))
    elif kind == 'goal' and msgtype == 'geometry_msgs/msg/PoseStamped':
        p = msg.pose.position
        if math.isfinite(p.x) and math.isfinite(p.y):
            robot.goal.append((t, p.x, p.y))
    elif kind == 'tracked' and msgtype == 'geometry_msgs/msg/PoseArray':
        robot.tracked.append((t, _finite_xy(msg.poses)))
    elif kind == 'urgency' and msgtype == 'nav_msgs/msg/OccupancyGrid':
        info = msg.info
        if info.width == 0 or info.height == 0 or len(msg.data) != info.width * info.height:
            return
        values = np.asarray(msg.data, dtype=float).reshape(info.height, info.width)
        values[values < 0] = np.nan
        robot.urgency.append(UrgencyGrid(t, values, (info.origin.position.x,
                                                     info.origin.position.y),
                                         float(info.resolution)))


def _save(fig, ax, legend: str, path: str, dpi: int = 100) -> str:
    """Add ax's legend (at legend) when it has labelled artists, write fig to path, close it."""
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc=legend, fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def _colour(index: int):
    return COLOURS[index % len(COLOURS)]


def _target_paths(run: TeamRun, ax) -> None:
    """Draw the true target paths (by index while the count is constant) in grey."""
    if not run.truth_targets:
        return
    segment: list = []
    for _, xy in run.truth_targets + [(None, None)]:
        if xy is not None and (not segment or len(xy) == len(segment[-1])):
            segment.append(xy)
            continue
        if segment and len(segment[0]):
            stack = np.stack(segment)       # (K, N, 2)
            for j in range(stack.shape[1]):
                ax.plot(stack[:, j, 0], stack[:, j, 1], color='0.7', lw=0.8, zorder=1)
        segment = [xy] if xy is not None else []
    last = run.truth_targets[-1][1]
    if len(last):
        ax.scatter(last[:, 0], last[:, 1], s=18, c='0.4', marker='o', zorder=2,
                   label='targets (truth, end)')


def draw_trajectories(run: TeamRun, out: str) -> str:
    """Draw robot paths, goals, reported targets and true target paths; return the PNG path."""
    fig, ax = plt.subplots(figsize=(8, 8))
    _target_paths(run, ax)
    for i, (name, robot) in enumerate(sorted(run.robots.items())):
        colour = _colour(i)
        path = robot.path
        if len(path):
            ax.plot(path[:, 1], path[:, 2], color=colour, lw=2, label=f'{name} path', zorder=4)
            ax.scatter(path[0, 1], path[0, 2], color=colour, marker='o', s=60, zorder=5,
                       edgecolor='k')
            ax.scatter(path[-1, 1], path[-1, 2], color=colour, marker='^', s=90, zorder=5,
                       edgecolor='k')
        goals = np.array(robot.goal, dtype=float).reshape(-1, 3)
        if len(goals):
            ax.plot(goals[:, 1], goals[:, 2], color=colour, lw=0.8, ls='--', alpha=0.6, zorder=3)
            ax.scatter(goals[:, 1], goals[:, 2], color=colour, marker='x', s=25, alpha=0.7,
                       zorder=3, label=f'{name} goals')
        if robot.tracked:
            seen = np.concatenate([xy for _, xy in robot.tracked])
            if len(seen):
                ax.scatter(seen[:, 0], seen[:, 1], color=colour, marker='.', s=4, alpha=0.25,
                           zorder=2)
    ax.set_aspect('equal', adjustable='datalim')
    ax.set_xlabel('x (m, map, east)')
    ax.set_ylabel('y (m, map, north)')
    ax.set_title('Trajectories: robots (o start, ^ end), goals (x), targets (grey)')
    ax.grid(True, alpha=0.3)
    return _save(fig, ax, 'best', os.path.join(out, 'trajectories.png'))


def draw_observation(run: TeamRun, out: str) -> str:
    """Draw the Observation over time and the per-robot tracked-target counts."""
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    if run.observation:
        obs = np.array(run.observation)
        top.plot(obs[:, 0], obs[:, 1], color='k', lw=1.5, label='/sim/observation')
        top.set_ylim(0, max(100.0, float(np.nanmax(obs[:, 1])) * 1.05))
        top.legend(loc='lower right')
    else:
        top.text(0.5, 0.5, 'no /sim/observation in this bag', ha='center', va='center',
                 transform=top.transAxes)
    top.set_ylabel('Observation (%)')
    top.grid(True, alpha=0.3)
    for i, (name, robot) in enumerate(sorted(run.robots.items())):
        if robot.tracked:
            counts = np.array([(t, len(xy)) for t, xy in robot.tracked], dtype=float)
            bottom.step(counts[:, 0], counts[:, 1], where='post', color=_colour(i), label=name)
    if run.truth_targets:
        total = np.array([(t, len(xy)) for t, xy in run.truth_targets], dtype=float)
        bottom.step(total[:, 0], total[:, 1], where='post', color='0.5', ls=':',
                    label='targets in world')
    bottom.set_xlabel('time since start of recording (s)')
    bottom.set_ylabel('targets reported tracked')
    bottom.grid(True, alpha=0.3)
    return _save(fig, bottom, 'upper right', os.path.join(out, 'observation.png'))


def snapshot_times(run: TeamRun, count: int) -> list[float]:
    """Return up to count times, evenly spread over the span where urgency grids exist."""
    stamps = sorted(g.stamp for r in run.robots.values() for g in r.urgency)
    if not stamps or count <= 0:
        return []
    if count == 1 or stamps[0] == stamps[-1]:
        return [stamps[-1]]
    return [float(t) for t in np.linspace(stamps[0], stamps[-1], count)]


def draw_urgency(run: TeamRun, out: str, t: float, index: int) -> Optional[str]:
    """Draw every robot's urgency grid nearest to time t with the scene on top."""
    names = [n for n, r in sorted(run.robots.items()) if r.urgency]
    if not names:
        return None
    order = sorted(run.robots)
    fig, axes = plt.subplots(1, len(names), figsize=(5 * len(names), 5), squeeze=False)
    targets = run.targets_at(t)
    for ax, name in zip(axes[0], names):
        robot = run.robots[name]
        grid = min(robot.urgency, key=lambda g: abs(g.stamp - t))
        image = ax.imshow(grid.values, origin='lower', extent=grid.extent, cmap='viridis',
                          vmin=0, vmax=100, interpolation='nearest')
        if targets is not None and len(targets):
            ax.scatter(targets[:, 0], targets[:, 1], s=20, c='w', edgecolor='k',
                       label='targets (truth)')
        for other in order:
            where = run.robots[other].position_at(grid.stamp)
            if where is None:
                continue
            colour = _colour(order.index(other))
            ax.scatter(*where, s=120 if other == name else 60, color=colour, edgecolor='k',
                       marker='^', label=other, zorder=5)
        goal = robot.goal_at(grid.stamp)
        if goal is not None:
            ax.scatter(*goal, s=200, marker='*', color='r', edgecolor='k', zorder=6,
                       label=f'{name} goal')
        ax.set_title(f'{name} urgency at t = {grid.stamp:.1f} s')
        ax.set_xlabel('x (m)')
        ax.set_ylabel('y (m)')
        ax.legend(loc='upper right', fontsize=7)
        fig.colorbar(image, ax=ax, fraction=0.046, pad=0.04, label='urgency (0-100)')
    path = os.path.join(out, f'urgency_{index:02d}.png')
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def final_observation(run: TeamRun) -> Optional[float]:
    """Return the last /sim/observation value, or None when the bag has none."""
    return run.observation[-1][1] if run.observation else None


def write_html(run: TeamRun, out: str, figures: list[tuple[str, str]]) -> str:
    """Write index.html with a summary table and every figure; return its path."""
    obs = final_observation(run)
    rows = [('bag', run.path), ('recorded span', f'{run.duration:.1f} s'),
            ('robots', ', '.join(sorted(run.robots)) or 'none'),
            ('final Observation', f'{obs:.1f} %' if obs is not None else 'not recorded')]
    for name, robot in sorted(run.robots.items()):
        path = robot.path
        travelled = float(np.sum(np.hypot(*np.diff(path[:, 1:], axis=0).T))) if len(path) > 1 \
            else 0.0
        rows.append((f'{name}', f'{len(path)} poses, {travelled:.1f} m travelled, '
                                f'{len(robot.goal)} goals, {len(robot.urgency)} urgency grids'))
    parts = ['<!DOCTYPE html>', '<html><head><meta charset="utf-8">',
             '<title>region_tracking run report</title>',
             '<style>body{font-family:sans-serif;max-width:1400px;margin:auto}'
             'td,th{padding:2px 10px;text-align:left}img{max-width:100%}</style>',
             '</head><body>', '<h1>region_tracking run report</h1>', '<table>']
    parts += [f'<tr><th>{html.escape(k)}</th><td>{html.escape(v)}</td></tr>' for k, v in rows]
    parts += ['</table>', '<h2>Figures</h2>']
    for caption, png in figures:
        parts.append(f'<figure><img src="{html.escape(os.path.basename(png))}" '
                     f'alt="{html.escape(caption)}"><figcaption>{html.escape(caption)}'
                     '</figcaption></figure>')
    parts += ['<h2>Topics</h2>', '<table><tr><th>topic</th><th>type</th><th>messages</th></tr>']
    parts += [f'<tr><td>{html.escape(t)}</td><td>{html.escape(run.types[t])}</td>'
              f'<td>{run.counts.get(t, 0)}</td></tr>' for t in sorted(run.types)]
    parts.append('</table>')
    if run.ignored:
        parts.append('<p>Recorded but not drawn: ' + html.escape(', '.join(run.ignored)) +
                     '</p>')
    parts.append('</body></html>')
    path = os.path.join(out, 'index.html')
    with open(path, 'w', encoding='utf-8') as handle:
        handle.write('\n'.join(parts) + '\n')
    return path


def make_report(bag: str, out: str, snapshots: int = 4) -> tuple[str, TeamRun]:
    """Read bag, draw every figure into out, write out/index.html; return (html, run)."""
    run = load_run(bag)
    os.makedirs(out, exist_ok=True)
    figures = [
        ('Where everyone went: robot paths (team/pose), the goals each planner chose and the '
         'true target paths.', draw_trajectories(run, out)),
        ('Observation over time (Eq. 1, from the sim) and the targets each robot reported.',
         draw_observation(run, out)),
    ]
    for i, t in enumerate(snapshot_times(run, snapshots)):
        png = draw_urgency(run, out, t, i)
        if png:
            figures.append((f'Urgency u = Dt / Dr as each planner saw it near t = {t:.1f} s; '
                            'the red star is the goal it chose (bright = urgent).', png))
    return write_html(run, out, figures), run


def main(argv: Optional[list[str]] = None) -> int:
    """Command line entry: report BAG [-o OUT] [--snapshots K]."""
    parser = argparse.ArgumentParser(prog='report', description=__doc__.strip().splitlines()[0])
    parser.add_argument('bag', help='rosbag2 directory (as written by record)')
    parser.add_argument('-o', '--output', default='', help='output directory '
                        '(default: <bag>_report)')
    parser.add_argument('--snapshots', type=int, default=4, help='urgency snapshots to draw')
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    if not os.path.isfile(os.path.join(args.bag, 'metadata.yaml')):
        print(f'[FATAL] {args.bag} is not a rosbag2 directory (no metadata.yaml)',
              file=sys.stderr)
        return 2
    out = args.output or args.bag.rstrip('/') + '_report'
    page, run = make_report(args.bag, out, max(0, args.snapshots))
    obs = final_observation(run)
    if obs is not None:
        print(f'final Observation: {obs:.2f} %')
    print(f'report written: {page}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
