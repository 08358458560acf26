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
Honest stops: how often a stop of the team is not clean, over many start / plan / stop cycles.

Three kinds of cycle, each on a fresh ROS domain of its own:

- ``launch``: `ros2 launch region_tracking sim_team.launch.py` (sim world + 3 robots, 13
  processes), started, left to plan until every robot published a goal, then Ctrl-C (SIGINT
  to the process group, as a terminal sends it);
- ``sim_team``: `ros2 run region_tracking sim_team` (its own process tree, 3 robots), SIGINT
  to the group mid-run;
- ``pairs``: one `robot` process (the installed executable, no `ros2 run` around it) sent
  SIGTERM and SIGINT (either order) 0-100 ms apart, as `timeout`, systemd or a terminal plus
  a supervisor deliver them.

Counted per cycle: exits by the stop deadline (runtime/exit_deadline.py's message), SIGKILLs or
SIGTERMs sent by launch, tracebacks, non-zero exit codes (of launch, and of every node launch
reports), and cycles that needed the harness's own escalation. Goal: 0 of each.

    python benchmarks/bench_stops.py [--launch 50] [--sim-team 50] [--pairs 2] [--out FILE]

Needs the ros2 CLI (a ROS install, or the ros2-cli kit beside the project, as the CLI tests).
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, 'test'))
sys.path.insert(0, ROOT)

import launch_output  # noqa: E402 - test/launch_output.py, shared with the CLI tests

#: Delays between the two signals of a pair, s.
PAIR_DELAYS = (0.0, 0.01, 0.025, 0.05, 0.075, 0.1)
#: Longest wait for a stop before the harness escalates itself (launch's own SIGTERM comes at
#: 20 s, its SIGKILL 10 s later: both are inside this).
STOP_WAIT = 60.0
PY_SPY = os.path.join(os.path.dirname(sys.executable), 'py-spy')
#: A stop still running this long after the signal gets its native stacks dumped, s.
STACKS_AFTER = 5.0
#: What a cycle counts. launch_sigint_noise is no fault: launch's own KeyboardInterrupt in a
#: weakref callback (test/launch_output.py), counted so that it shows.
COUNTERS = ('cycles', 'deadline', 'sigterm_by_launch', 'sigkill_by_launch', 'traceback',
            'nonzero', 'escalated', 'no_plan', 'launch_sigint_noise')


def classify(output: str, code: int, escalated: bool, launched: bool) -> dict:
    """Return the fault counts of one stopped cycle from its output and exit code."""
    from region_tracking.runtime.exit_deadline import EXIT_MARK
    died = re.findall(r'process has died \[pid \d+, exit code (-?\d+)', output)
    return {
        'deadline': output.count(EXIT_MARK),
        'sigterm_by_launch': len(re.findall(r"sending signal 'SIGTERM'", output)),
        'sigkill_by_launch': len(re.findall(r"sending signal 'SIGKILL'", output)),
        'traceback': len(launch_output.faults(output, launched=launched)),
        'launch_sigint_noise': launch_output.launch_sigint_noise(output) if launched else 0,
        'nonzero': int(code != 0) + len(died),
        'escalated': int(escalated),
    }


def _group_pids(group: int) -> list[int]:
    """Return the pids of the processes in process group `group`."""
    pids = []
    for entry in os.listdir('/proc'):
        if entry.isdigit():
            try:
                with open(f'/proc/{entry}/stat', encoding='ascii', errors='replace') as stat:
                    fields = stat.read().rsplit(')', 1)[1].split()
            except OSError:
                continue
            if int(fields[2]) == group:
                pids.append(int(entry))
    return pids


def dump_native_stacks(group: int, path: str) -> None:
    """Append `py-spy dump --native` of every process still in the group to path."""
    with open(path, 'a', encoding='utf-8') as out:
        for pid in _group_pids(group):
            try:
                with open(f'/proc/{pid}/cmdline', 'rb') as handle:
                    command = handle.read().replace(b'\0', b' ').decode(errors='replace')
            except OSError:
                continue
            out.write(f'==== pid {pid}: {command}\n')
            out.flush()
            try:
                spy = subprocess.run([PY_SPY, 'dump', '--native', '--pid', str(pid)],
                                     capture_output=True, text=True, timeout=30)
                out.write(spy.stdout + spy.stderr)
                if 'destroy' in spy.stdout:     # a teardown still running: every native stack
                    out.flush()
                    subprocess.run(['gdb', '-p', str(pid), '-batch', '-nx', '-ex',
                                    'thread apply all bt'], stdout=out,
                                   stderr=subprocess.STDOUT, timeout=30)
            except (OSError, subprocess.TimeoutExpired) as error:
                out.write(f'stack dump failed: {error}\n')


def _stop_group(popen: subprocess.Popen, first: int = signal.SIGINT,
                stacks: str = '', group: bool = True) -> tuple[int, bool]:
    """Signal popen's process group (or popen); wait; escalate only if it does not end."""
    (os.killpg if group else os.kill)(popen.pid, first)
    try:
        return popen.wait(timeout=STACKS_AFTER), False
    except subprocess.TimeoutExpired:
        if stacks:
            dump_native_stacks(popen.pid, stacks)
    try:
        return popen.wait(timeout=STOP_WAIT), False
    except subprocess.TimeoutExpired:
        pass
    for sig in (signal.SIGTERM, signal.SIGKILL):
        try:
            os.killpg(popen.pid, sig)
        except ProcessLookupError:
            break
        try:
            return popen.wait(timeout=10.0), True
        except subprocess.TimeoutExpired:
            continue
    return popen.wait(), True


def _terminal_signals() -> None:
    """In the child: SIGINT and SIGTERM as a terminal's command has them (default actions)."""
    # A benchmark started in the background (`nohup ... &`) ignores SIGINT, and an ignored
    # signal stays ignored across exec: `ros2 launch` then never saw the Ctrl-C.
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, signal.SIG_DFL)


def _wait_for(path: str, pattern: re.Pattern, count: int, timeout: float) -> bool:
    """Wait until the file at path has count matches of pattern; True if it did in time."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        with open(path, encoding='utf-8', errors='replace') as handle:
            if len(set(pattern.findall(handle.read()))) >= count:
                return True
        time.sleep(0.5)
    return False


class Cycles:
    """Start and stop one kind of command again and again on fresh domains; count faults."""

    def __init__(self, ros2_env: dict, install: str, log_dir: str) -> None:
        """Keep the sourced ros2 environment and the workspace's install directory."""
        from ros2_cli import Ros2
        self.session = Ros2(ros2_env, install, 'bench')
        self.log_dir = log_dir
        self.counts: dict[str, collections.Counter] = {}
        self.examples: dict[str, list[str]] = collections.defaultdict(list)

    def _env(self, domain: int) -> dict:
        env = dict(self.session.env)
        home = tempfile.mkdtemp(prefix='rt_bench_stops_')
        env.update({'ROS_DOMAIN_ID': str(domain), 'ROS_HOME': home,
                    'ROS_LOG_DIR': os.path.join(home, 'log')})
        return env

    def run(self, kind: str, argv: list[str], index: int, plan_pattern: str, plans: int,
            first: int = signal.SIGINT, second: int = 0, delay: float = 0.0) -> dict:
        """One cycle: start argv, wait for plans, stop it; return its fault counts."""
        env = self._env(self.session.domain_id)
        log = os.path.join(self.log_dir, f'{kind}_{index:03d}.log')
        with open(log, 'w', encoding='utf-8') as out:
            popen = subprocess.Popen(argv, env=env, stdout=out, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL, start_new_session=True,
                                     cwd=env['ROS_HOME'], preexec_fn=_terminal_signals)
            planned = _wait_for(log, re.compile(plan_pattern), plans, 90.0)
            if second:          # a pair, as `timeout` or systemd send it: to the process
                os.kill(popen.pid, first)
                time.sleep(delay)
                code, escalated = _stop_group(popen, second, log + '.stacks', group=False)
            else:
                code, escalated = _stop_group(popen, first, log + '.stacks')
        with open(log, encoding='utf-8', errors='replace') as handle:
            output = handle.read()
        faults = classify(output, code, escalated, launched=launch_output.is_launch(argv))
        faults['no_plan'] = int(not planned)
        counter = self.counts.setdefault(kind, collections.Counter())
        counter['cycles'] += 1
        counter.update({k: v for k, v in faults.items() if v})
        if any(faults.values()):
            self.examples[kind].append(log)
        print(f'{kind} {index}: code {code} ' + ' '.join(
            f'{k}={v}' for k, v in faults.items() if v), flush=True)
        return faults


def measure(launch: int, sim_team: int, pairs: int, log_dir: str) -> dict:
    """Run the cycles; return {kind: counts} and the logs of faulty cycles."""
    from ros2_cli import colcon_build, ros2_base_env
    base, origin = ros2_base_env()
    workspace = tempfile.mkdtemp(prefix='rt_bench_stops_ws_')
    install = colcon_build(workspace)
    cycles = Cycles(base, install, log_dir)
    goal = r'\[(robot\d+)\.planner\]: goal \('
    for i in range(launch):
        cycles.run('launch', ['ros2', 'launch', 'region_tracking', 'sim_team.launch.py'], i,
                   goal, 3)
    for i in range(sim_team):
        cycles.run('sim_team', ['ros2', 'run', 'region_tracking', 'sim_team',
                                '--duration', '600'], i, r't = +(\d+)\.\d s  Observation', 2)
    index = 0
    robot = os.path.join(install, 'region_tracking', 'lib', 'region_tracking', 'robot')
    for _ in range(pairs):
        for first, second in ((signal.SIGTERM, signal.SIGINT), (signal.SIGINT, signal.SIGTERM)):
            for delay in PAIR_DELAYS:
                cycles.run('pairs', [robot, '--ros-args', '-r', '__ns:=/robot1'], index,
                           r'robot /robot1 (running)', 1, first=first, second=second,
                           delay=delay)
                index += 1
    return {'origin': origin, 'counts': {k: dict(v) for k, v in cycles.counts.items()},
            'faulty_logs': dict(cycles.examples)}


def run() -> list:
    """Benchmark entry for run_all.py: a short version (5 launch, 5 sim_team, 1 pair set)."""
    result = measure(5, 5, 1, tempfile.mkdtemp(prefix='rt_bench_stops_logs_'))
    rows = []
    for kind, counts in result['counts'].items():
        faults = sum(v for k, v in counts.items() if k != 'cycles')
        rows.append({'name': f'stop faults, {kind} ({counts["cycles"]} cycles)',
                     'value': faults, 'unit': 'faults', 'goal': '0', 'met': faults == 0,
                     'note': ', '.join(f'{k} {v}' for k, v in counts.items() if k != 'cycles')})
    return rows


def main(argv=None) -> int:
    """Run the cycles given on the command line; print and write the table."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--launch', type=int, default=50)
    parser.add_argument('--sim-team', type=int, default=50)
    parser.add_argument('--pairs', type=int, default=2, help='sets of 12 signal pairs')
    parser.add_argument('--out', default=os.path.join(HERE, 'results', 'stops.json'))
    parser.add_argument('--log-dir', default=None)
    args = parser.parse_args(argv)
    log_dir = args.log_dir or tempfile.mkdtemp(prefix='rt_bench_stops_logs_')
    os.makedirs(log_dir, exist_ok=True)
    result = measure(args.launch, args.sim_team, args.pairs, log_dir)
    result['date'] = time.strftime('%Y-%m-%d %H:%M:%S')
    _append_run(args.out, result)
    print('| cycles | ' + ' | '.join(COUNTERS[1:]) + ' |')
    for kind, counts in result['counts'].items():
        print(f'| {kind} {counts.get("cycles", 0)} | '
              + ' | '.join(str(counts.get(k, 0)) for k in COUNTERS[1:]) + ' |')
    print(f'logs in {log_dir}; wrote {args.out}')
    return 0


def _append_run(path: str, result: dict) -> None:
    """Add result to the 'runs' of the JSON file at path (kept: earlier runs are history)."""
    record = {'runs': []}
    if os.path.exists(path):
        with open(path, encoding='utf-8') as handle:
            record = json.load(handle)
    record.setdefault('runs', []).append(
        {k: v for k, v in result.items() if k != 'origin'})
    record['origin'], record['date'] = result.get('origin', ''), result['date']
    with open(path, 'w', encoding='utf-8') as handle:
        json.dump(record, handle, indent=2)


if __name__ == '__main__':
    sys.exit(main())
