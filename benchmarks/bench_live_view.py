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
The CPU the live view adds to a running team: 3 robots, 12 targets, sim at 1x real time.

The sim world and three `robot` processes on sim time (as sim_team starts them), then the
live view exactly as `sim_team --live` starts it. CPU time of the live view process from
/proc over a window, in percent of one core: first with no client connected, then with a
Foxglove WebSocket client (test/foxglove_ws.py, in this process, so its own decoding is not
counted) subscribed to every channel it serves, which is the most it can cost.

    python benchmarks/bench_live_view.py            # prints the rows
"""

import os
import socket
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, 'test'))
sys.path.insert(0, ROOT)
sys.path.insert(0, HERE)

from bench_robot import cpu_seconds as _cpu_seconds  # noqa: E402 - one /proc CPU reader

WARMUP = 5.0         # s after every robot has a goal and the live view serves
IDLE_WINDOW = 30.0   # s measured without a client
WINDOW = 60.0        # s measured with a client subscribed to everything
GOAL = 5.0           # % of a core


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(('127.0.0.1', 0))
        return sock.getsockname()[1]


def _window(procs, seconds, during=None):
    """Return (CPU % of a core per process, wall s) over a window of about seconds."""
    before = [_cpu_seconds(p.popen.pid) for p in procs]
    start = time.monotonic()
    if during is None:
        time.sleep(seconds)
    else:
        during(seconds)
    wall = time.monotonic() - start
    after = [_cpu_seconds(p.popen.pid) for p in procs]
    return [100.0 * (a - b) / wall for a, b in zip(after, before)], wall


def run():
    """Measure the live view's CPU without and with a subscribed client; return the rows."""
    from foxglove_ws import LiveClient
    from region_tracking.tools.live_view import channel_topics
    from region_tracking.tools.sim_team import live_command, robot_command, robot_names, \
        sim_command
    from ros_harness import RosEnv
    names = robot_names(3)
    served = channel_topics(names)
    env = RosEnv()
    client = None
    try:
        sim = env.start(sim_command(names, 12, 0, 1.0), name='sim')
        robots = [env.start(robot_command(n, 'global_max'), name=n) for n in names]
        for robot in robots:
            robot.wait_for(r'goal \(', timeout=120)
        port = _free_port()
        live = env.start(live_command(names, '127.0.0.1', port), name='live_view')
        live.wait_for(r'serving on ws://', timeout=60)
        time.sleep(WARMUP)
        procs = [live] + robots + [sim]
        idle, idle_wall = _window(procs, IDLE_WINDOW)
        client = LiveClient(f'ws://127.0.0.1:{port}')
        client.wait_for(lambda c: set(served) <= set(c.topics()), timeout=30)
        client.subscribe(served)
        client.pump(WARMUP)
        count = sum(len(m) for m in client.messages.values())
        busy, wall = _window(procs, WINDOW, during=client.pump)
        received = sum(len(m) for m in client.messages.values()) - count
    finally:
        if client is not None:
            client.close()
        env.close()
    load = os.getloadavg()[0]
    team_idle, team_busy = sum(idle[1:]), sum(busy[1:])
    note = (f'{os.cpu_count()} CPUs, load average {load:.1f} (shared machine); the team '
            f'(sim_world + 3 robots) used {team_busy:.0f} % of a core in the same window')
    return [
        {'name': 'live view CPU, 3 robots at 1x, client subscribed to every channel',
         'value': busy[0], 'unit': '% of a core', 'goal': f'< {GOAL:g} %',
         'met': bool(busy[0] < GOAL),
         'note': f'{wall:.0f} s window, {received / wall:.0f} messages/s to the client '
                 f'over {len(served)} channels; ' + note},
        {'name': 'live view CPU, 3 robots at 1x, no client', 'value': idle[0],
         'unit': '% of a core', 'goal': f'< {GOAL:g} %', 'met': bool(idle[0] < GOAL),
         'note': f'{idle_wall:.0f} s window; team {team_idle:.0f} % of a core'},
    ]


def main():
    """Print the rows."""
    for row in run():
        print(row)
    return 0


if __name__ == '__main__':
    sys.exit(main())
