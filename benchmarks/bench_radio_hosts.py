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
Radio sizing: what each robot sends and receives over the radio, with every robot its own host.

The team runs across network namespaces (region_tracking/tools/hosts.py, root needed): one
host per robot on a bridge (the radio), the sim world on a host of its own wired to each
robot apart (its sensor stream is not radio traffic, and not counted). Per run:

- the team of N minus its last robot starts; once everyone heard everyone, the last robot
  starts: its **join time** is from its "robot ... running" log line (its nodes are built;
  its DDS participant has existed since the first of them) to the last teammate's
  "teammate /robotN heard" (log stamps, one clock), and from its process start (Python
  start-up and imports included) to the same;
- then, over --window wall seconds, the bytes/s each robot sends (egress of its radio link)
  and receives (egress of its bridge port), split by the htb counters into RTPS discovery
  (metatraffic ports) and RTPS user data; mean and max over the robots;
- with --heal, robot1's radio link goes down for --partition s (beyond the 20 s DDS lease)
  and up: the **re-merge time** is from the link up to the last "teammate ... heard" of
  robot1 and its teammates;
- with --limit, every robot's radio is rate limited (htb token bucket) from the start: does
  every robot still plan for the whole team, the Observation over the window (the sim's
  /sim/observed_count / 12 targets, averaged), packets the link dropped, teammates forgotten.

- the **joining robot's discovery bytes**: what it sent on the RTPS metatraffic ports from
  before its process started to JOIN_COUNT_S after its "running" line (its whole join, plus
  the periodic announcements of that time).

Variants (:data:`VARIANTS`), flat mode: ``before`` (unicast, tracker_adapter broadcast_rate
5 Hz, the defaults before this benchmark), ``multicast`` (team topics by multicast:
tools/team_multicast_profile.py), ``multicast+2.5Hz`` (also broadcast_rate 2.5 Hz,
config/tracker_adapter.yaml's value now), ``flat+static`` (static peers, every multicast
packet dropped on every link). Radio mode (``robot --radio``: each robot's own graph on a
local domain with the sim on its wire, the team through its team_link): ``radio``,
``radio+static`` (multicast dropped), ``+reliable`` (/team/reports reliable), ``-named``
(no /<robot>/team/* on the team domain). With ``--limit`` a radio-mode robot is also told
its link rate (team_link ``link_rate``).

    sudo python benchmarks/bench_radio_hosts.py [--sizes 2 4 6 9] [--variants before multicast]
        [--limits ''] [--heal] [--window 20] [--rmw rmw_cyclonedds_cpp]
        [--out benchmarks/results/radio_hosts.json]
    python benchmarks/bench_radio_hosts.py --table [--all]

Results are appended to --out (JSON lines) and the table printed (markdown); ``--table``
only prints the reference table of docs/deployment.md from --out (the last row of each
robots, variant, limit and rmw; a row whose sim ran below TRUSTED_RTF of real time notes
the machine's load), ``--all`` every row. Not CI; heavy:
run alone on the machine (``flock /work/coord/machine.lock`` here); numbers depend on the sim
running at real time (the run reports the sim's real-time factor over the window) and each
row notes the load average before it. :func:`run` (benchmarks/run_all.py) runs one short
radio-mode team of 4.
"""

import argparse
import json
import os
import statistics
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from region_tracking.tools import hosts as hostlib  # noqa: E402
from region_tracking.tools.host_team import HostTeam, LoggedProcess  # noqa: E402
from region_tracking.tools.sim_team import robot_names  # noqa: E402
from region_tracking.tools.team_multicast_profile import write_profile  # noqa: E402

#: name: robot parameters, team topics by the multicast profile (flat mode), radio mode,
#: static peers with every multicast packet dropped on every link. broadcast_rate is given
#: explicitly: 5 Hz was the default before, 2.5 Hz is config/tracker_adapter.yaml's value.
VARIANTS = {
    'before': {'params': ['broadcast_rate:=5.0']},
    'multicast': {'params': ['broadcast_rate:=5.0'], 'profile': True},
    'multicast+2.5Hz': {'params': ['broadcast_rate:=2.5'], 'profile': True},
    'flat+static': {'params': ['broadcast_rate:=2.5'], 'static': True},
    'radio': {'params': [], 'radio': True},
    'radio+static': {'params': [], 'radio': True, 'static': True},
    'radio+reliable': {'params': ['reliable:=true'], 'radio': True},
    'radio+static+reliable': {'params': ['reliable:=true'], 'radio': True, 'static': True},
    'radio-named': {'params': ['named_topics:=false'], 'radio': True},
    'radio+static-named': {'params': ['named_topics:=false'], 'radio': True, 'static': True},
}
#: After its "robot ... running" line, the joining robot's discovery bytes are counted this
#: long (its whole join: it hears every teammate and every teammate hears it well inside).
JOIN_COUNT_S = 10.0
PEER_TIMEOUT = 3.0


def counts_total(counts: dict, way: str, kind: str) -> int:
    """Return bytes of one way and kind of a radio_counts result."""
    return counts[way][kind][0]


def observed(proc: LoggedProcess) -> list:
    """Return the /sim/observed_count values an echo printed so far."""
    values = []
    for line in proc.lines():
        if line.startswith('{'):
            try:
                values.append(int(json.loads(line)['data']))
            except (ValueError, KeyError):
                pass
    return values


def sim_seconds(proc: LoggedProcess) -> list:
    """Return the /clock stamps (s) an echo printed so far."""
    values = []
    for line in proc.lines():
        if line.startswith('{'):
            try:
                clock = json.loads(line)['clock']
                values.append(clock['sec'] + clock['nanosec'] * 1e-9)
            except (ValueError, KeyError):
                pass
    return values


def one_run(size: int, variant: str, limit: str, heal: bool, window: float,
            partition: float, env: dict, log_dir: str) -> dict:
    """Run one team; return its measurements."""
    spec = VARIANTS[variant]
    params = list(spec['params'])
    names = robot_names(size)
    result = {'robots': size, 'variant': variant, 'limit': limit or 'none',
              'rmw': env.get('RMW_IMPLEMENTATION') or 'rmw_fastrtps_cpp',
              'window_s': window, 'load_before': os.getloadavg()[0],
              'date': time.strftime('%Y-%m-%d %H:%M')}
    if limit and spec.get('radio'):
        params.append(f'link_rate:={hostlib.parse_rate(limit):.0f}')
    with hostlib.Hosts(names, sim=True) as hosts:
        profile = (write_profile(os.path.join(log_dir, 'team_profile.xml'), names,
                                 int(env['ROS_DOMAIN_ID'])) if spec.get('profile') else None)
        team = HostTeam(hosts, env, log_dir, robot_params=[f'peer_timeout:={PEER_TIMEOUT}']
                        + params, team_profile=profile, static_peers=bool(spec.get('static')),
                        radio=bool(spec.get('radio')))
        try:
            if spec.get('static'):
                hosts.drop_multicast()
            if limit:
                hosts.limit(limit)
            for name in names[:-1]:
                team.start_robot(name)
            team.start_sim()
            # The observers (on the sim host) start with the sim: a participant that appears
            # later makes every robot announce itself again, on the radio too.
            count = LoggedProcess('observed', hosts['sim'], [
                sys.executable, '-m', 'region_tracking.tools.topic', 'echo',
                '/sim/observed_count', 'std_msgs/msg/Int32', '--reliable'],
                team.host_environment('sim'), os.path.join(log_dir, 'observed.log'))
            clock = LoggedProcess('clock', hosts['sim'], [
                sys.executable, '-m', 'region_tracking.tools.topic', 'echo', '/clock',
                'rosgraph_msgs/msg/Clock'], team.host_environment('sim'),
                os.path.join(log_dir, 'clock.log'))
            team.processes['observed'], team.processes['clock'] = count, clock
            t0 = time.monotonic()
            team.wait_heard(300.0, names[:-1])
            result['startup_s'] = round(time.monotonic() - t0, 1)
            join_counts = hosts.radio_counts(names[-1])
            joiner = team.start_robot(names[-1])
            _, started, _ = joiner.wait_for(r'robot /\S+ running', 120.0)
            heard = [team.processes[n].wait_for(f'teammate /{names[-1]} heard', 120.0)[1]
                     for n in names[:-1]]
            result['join_s'] = round(max(heard) - started, 2) if heard else None
            result['join_from_start_s'] = round(max(heard) - joiner.started, 2) \
                if heard else None
            team.wait_heard(120.0)
            result['joiner_hears_all_s'] = round(max(
                joiner.wait_for(f'teammate /{n} heard', 10.0)[1] for n in names[:-1])
                - started, 2) if size > 1 else None
            time.sleep(max(0.0, started + JOIN_COUNT_S - time.time()))
            joined = hosts.radio_counts(names[-1])
            result['joiner_discovery_bytes'] = (counts_total(joined, 'sent', 'discovery')
                                                - counts_total(join_counts, 'sent',
                                                               'discovery'))
            result['joiner_sent_bytes'] = sum(
                counts_total(joined, 'sent', k) - counts_total(join_counts, 'sent', k)
                for k in ('discovery', 'data', 'other'))
            time.sleep(5.0)
            marks = {n: len(team.processes[n].lines()) for n in names}
            before = {n: hosts.radio_counts(n) for n in names}
            obs0, clk0, w0 = len(observed(count)), sim_seconds(clock), time.monotonic()
            time.sleep(window)
            after = {n: hosts.radio_counts(n) for n in names}
            seconds = time.monotonic() - w0
            clk1 = sim_seconds(clock)
            if clk0 and clk1:
                rtf = (clk1[-1] - clk0[-1]) / seconds
                result['real_time_factor'] = round(rtf, 2)
                if rtf > 0.0:       # the team's reports follow sim time, discovery wall time
                    result['sent_data_per_sim_s'] = round(
                        statistics.mean((counts_total(after[n], 'sent', 'data') -
                                         counts_total(before[n], 'sent', 'data'))
                                        for n in names) / seconds / rtf)
            obs = observed(count)[obs0:]
            result['observation_pct'] = round(100.0 * statistics.mean(obs) / 12.0, 1) \
                if obs else None
            for way in ('sent', 'received'):
                for kind in ('discovery', 'data', 'other'):
                    per = [(counts_total(after[n], way, kind) -
                            counts_total(before[n], way, kind)) / seconds for n in names]
                    result[f'{way}_{kind}_mean'] = round(statistics.mean(per))
                    result[f'{way}_{kind}_max'] = round(max(per))
                per = [sum(counts_total(after[n], way, k) - counts_total(before[n], way, k)
                           for k in ('discovery', 'data', 'other')) / seconds for n in names]
                result[f'{way}_mean'] = round(statistics.mean(per))
                result[f'{way}_max'] = round(max(per))
            if size > 1:
                result['sent_per_teammate'] = round(result['sent_mean'] / (size - 1))
            result['dropped_packets'] = sum(
                after[n][w][k][2] - before[n][w][k][2]
                for n in names for w in after[n] for k in after[n][w])
            result['forgotten_in_window'] = sum(
                sum('forgot /' in line for line in team.processes[n].lines()[marks[n]:])
                for n in names)
            result['all_plan_for_team'] = all(
                team.processes[n].find(rf'goal \(.*; {size} robot\(s\)') is not None
                for n in names)
            if heal:
                marks = {n: len(team.processes[n].lines()) for n in names}
                hosts.radio_link('robot1', up=False)
                time.sleep(partition)
                marks = {n: len(team.processes[n].lines()) for n in names}
                hosts.radio_link('robot1', up=True)
                up = time.time()
                stamps = [team.processes['robot1'].wait_for(f'teammate /{n} heard', 60.0,
                                                            marks['robot1'])[1]
                          for n in names[1:]]
                stamps += [team.processes[n].wait_for('teammate /robot1 heard', 60.0,
                                                      marks[n])[1] for n in names[1:]]
                result['partition_s'] = partition
                result['remerge_s'] = round(max(stamps) - up, 2)
            result['alive'] = all(team.processes[n].alive() for n in names)
        except AssertionError as error:
            result['error'] = str(error).splitlines()[0][:300]
        finally:
            team.stop_all()
    result['load_after'] = os.getloadavg()[0]
    return result


def observation_run(size: int, variant: str, limit: str, at_sim_s: float, env: dict,
                    log_dir: str, seed: int = 3) -> dict:
    """
    Run the whole team from the start; return the sim's running Observation at at_sim_s.

    /sim/observation is the paper's Eq. 1 since the sim started (the sim world's seed fixes
    the targets' paths), so runs of the same seed compare on one number, taken when the sim
    clock passes at_sim_s.
    """
    spec = VARIANTS[variant]
    params = list(spec['params'])
    names = robot_names(size)
    result = {'robots': size, 'variant': variant, 'limit': limit or 'none',
              'rmw': env.get('RMW_IMPLEMENTATION') or 'rmw_fastrtps_cpp',
              'observation_sim_s': at_sim_s, 'seed': seed, 'load_before': os.getloadavg()[0],
              'date': time.strftime('%Y-%m-%d %H:%M')}
    if limit and spec.get('radio'):
        params.append(f'link_rate:={hostlib.parse_rate(limit):.0f}')
    with hostlib.Hosts(names, sim=True) as hosts:
        team = HostTeam(hosts, env, log_dir, robot_params=[f'peer_timeout:={PEER_TIMEOUT}']
                        + params, static_peers=bool(spec.get('static')),
                        radio=bool(spec.get('radio')), seed=seed)
        try:
            if spec.get('static'):
                hosts.drop_multicast()
            if limit:
                hosts.limit(limit)
            team.start()                    # every robot, then the sim: its clock starts
            echo = LoggedProcess('observation', hosts['sim'], [
                sys.executable, '-m', 'region_tracking.tools.topic', 'echo', '/sim/observation',
                'std_msgs/msg/Float64', '--reliable'], team.host_environment('sim'),
                os.path.join(log_dir, 'observation.log'))
            clock = LoggedProcess('clock', hosts['sim'], [
                sys.executable, '-m', 'region_tracking.tools.topic', 'echo', '/clock',
                'rosgraph_msgs/msg/Clock'], team.host_environment('sim'),
                os.path.join(log_dir, 'clock.log'))
            team.processes['observation'], team.processes['clock'] = echo, clock
            w0 = time.monotonic()
            deadline = w0 + 3.0 * at_sim_s + 60.0
            while time.monotonic() < deadline:
                clocks = sim_seconds(clock)
                if clocks and clocks[-1] >= at_sim_s:
                    break
                time.sleep(0.5)
            values = [float(json.loads(line)['data']) for line in echo.lines()
                      if line.startswith('{')]
            clocks = sim_seconds(clock)
            result['observation_running_pct'] = round(values[-1], 2) if values else None
            result['sim_s_reached'] = round(clocks[-1], 1) if clocks else None
            result['real_time_factor'] = round(clocks[-1] / (time.monotonic() - w0), 2) \
                if clocks else None
            result['forgotten'] = sum(sum('forgot /' in line for line in team.processes[n].lines())
                                      for n in names)
        except AssertionError as error:
            result['error'] = str(error).splitlines()[0][:300]
        finally:
            team.stop_all()
    result['load_after'] = os.getloadavg()[0]
    return result


#: The sort order of the limits in the reference table.
LIMIT_ORDER = ('none', '1mbit', '256kbit', '64kbit')
#: Below this sim real-time factor a row was taken on a loaded machine (less trustworthy).
TRUSTED_RTF = 0.9


def key(row: dict) -> tuple:
    """Return the configuration of a result row: (robots, variant, limit, rmw)."""
    return (row['robots'], row['variant'], row.get('limit', 'none'),
            row.get('rmw') or 'rmw_fastrtps_cpp')


def latest(rows: list) -> list:
    """
    Return the last row of each configuration (:func:`key`), in the reference table's order.

    Rows of --observation runs are left out (:func:`observation_table`). Order: radio mode
    first, then the RMW, the limit, the variant and the team size.
    """
    last = {key(r): r for r in rows if 'observation_sim_s' not in r}

    def order(row: dict) -> tuple:
        robots, variant, limit, rmw = key(row)
        return (not VARIANTS.get(variant, {}).get('radio', False), rmw != 'rmw_fastrtps_cpp',
                LIMIT_ORDER.index(limit) if limit in LIMIT_ORDER else len(LIMIT_ORDER),
                variant, robots)
    return sorted(last.values(), key=order)


def _remerge_failed(row: dict) -> bool:
    """Say whether a row's heal failed: a teammate not heard within 60 s of the link up."""
    return 'remerge_s' not in row and "heard' within" in row.get('error', '')


def _note(row: dict) -> str:
    """Return what a reader must know of a row: a loaded machine, a failure, starved robots."""
    notes = []
    rtf = row.get('real_time_factor')
    if rtf is not None and rtf < TRUSTED_RTF:
        notes.append(f"sim rtf {rtf:g}, load {row.get('load_before', 0.0):.1f} before")
    if 'error' in row and not _remerge_failed(row):
        notes.append('failed: ' + row['error'][:70])
    if row.get('all_plan_for_team') is False:
        notes.append('not every robot planned for the team '
                     f"({row.get('forgotten_in_window')} teammates forgotten in the window)")
    return '; '.join(notes)


def _cell(value) -> str:
    """Return a table cell: the value as measured, '-' where the row has none."""
    return '-' if value is None or value == '' else str(value)


def table(rows: list) -> str:
    """Return the rows as a markdown table, the columns of docs/deployment.md (radio mode)."""
    lines = ['| mode / variant | rmw | robots | limit | join s | re-merge s | sent B/s per robot '
             '| of it discovery | per teammate B/s | joiner discovery B | Observation % | date '
             '| note |', '|' + '---|' * 13]
    for r in rows:
        if 'observation_sim_s' in r:
            continue
        variant = r['variant']
        mode = variant if VARIANTS.get(variant, {}).get('radio') else f'flat: {variant}'
        per_teammate = r.get('sent_per_teammate')
        if per_teammate is None and 'sent_mean' in r and r['robots'] > 1:
            per_teammate = round(r['sent_mean'] / (r['robots'] - 1))   # one_run's formula
        remerge = 'not within 60' if _remerge_failed(r) else r.get('remerge_s')
        cells = [mode, key(r)[3], r['robots'], r.get('limit', 'none'), r.get('join_s'),
                 remerge, r.get('sent_mean'), r.get('sent_discovery_mean'), per_teammate,
                 r.get('joiner_discovery_bytes'), r.get('observation_pct'),
                 r.get('date', 'undated'), _note(r)]
        lines.append('| ' + ' | '.join(_cell(c) for c in cells) + ' |')
    return '\n'.join(lines)


def observation_table(rows: list) -> str:
    """Return the --observation rows as a markdown table ('' if there are none)."""
    found = [r for r in rows if 'observation_sim_s' in r]
    if not found:
        return ''
    lines = ['| variant | rmw | robots | limit | seed | Observation % at sim s | sim rtf | load '
             '| date |', '|' + '---|' * 9]
    for r in found:
        cells = [r['variant'], key(r)[3], r['robots'], r.get('limit', 'none'), r.get('seed', 3),
                 f"{_cell(r.get('observation_running_pct'))} at {r['observation_sim_s']:g}",
                 r.get('real_time_factor'), round(r.get('load_before', 0.0), 1),
                 r.get('date', 'undated')]
        lines.append('| ' + ' | '.join(_cell(c) for c in cells) + ' |')
    return '\n'.join(lines)


def cyclone_environment(base: dict) -> dict:
    """Return base with the rmw-cyclonedds kit's environment (built onto this venv if new)."""
    import subprocess
    kit = os.path.join(os.path.dirname(os.path.dirname(HERE)), 'shared', 'rmw-cyclonedds',
                       'build.sh')
    env_sh = subprocess.run(['bash', kit, sys.executable], check=True, capture_output=True,
                            text=True).stdout.strip().splitlines()[-1]
    out = subprocess.run(['bash', '-c', 'source "$1" >/dev/null && env -0', '_', env_sh],
                         check=True, capture_output=True, env=base).stdout
    return dict(item.split('=', 1) for item in out.decode().split('\0') if '=' in item)


def run() -> list:
    """For benchmarks/run_all.py: one short radio-mode team of 4 (root only), its numbers."""
    reason = hostlib.unavailable_reason()
    if reason:
        return [{'name': 'radio hosts (4 robots, radio mode)', 'value': float('nan'),
                 'unit': '', 'note': f'not run: {reason}'}]
    log_dir = tempfile.mkdtemp(prefix='radio_4_')
    env = dict(os.environ, ROS_DOMAIN_ID='173', ROS_HOME=os.path.join(log_dir, 'home'),
               ROS_LOG_DIR=os.path.join(log_dir, 'home', 'log'), PYTHONUNBUFFERED='1',
               RCUTILS_COLORIZED_OUTPUT='0')
    r = one_run(4, 'radio', '', False, 10.0, 30.0, env, log_dir)
    note = r.get('error', '') or f"rtf {r.get('real_time_factor')}, logs {log_dir}"
    return [
        {'name': 'radio mode, 4 robots: joiner heard by all after its running line',
         'value': r.get('join_s', float('nan')), 'unit': 's', 'goal': '<= 3 (256 kbit/s)',
         'met': r.get('join_s') is not None and r['join_s'] <= 3.0, 'note': note},
        {'name': 'radio mode, 4 robots: sent per robot', 'value': r.get('sent_mean'),
         'unit': 'B/s', 'goal': '<= 5000 (9 robots)', 'note': note},
        {'name': 'radio mode, 4 robots: discovery bytes of the joining robot',
         'value': r.get('joiner_discovery_bytes'), 'unit': 'B',
         'goal': '<= 20000 (9 robots)', 'note': note},
    ]


def main() -> int:
    """Run the grid of the command line; append each result to --out."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--sizes', type=int, nargs='+', default=[2, 4, 6, 9])
    parser.add_argument('--variants', nargs='+', default=['before', 'multicast'],
                        choices=sorted(VARIANTS))
    parser.add_argument('--limits', nargs='+', default=[''],
                        help="rates like 256kbit ('' = no limit)")
    parser.add_argument('--heal', action='store_true', help='measure a partition and heal')
    parser.add_argument('--observation', type=float, default=0.0, metavar='SIM_S',
                        help='instead: the whole team from the start, the running Observation '
                        'at SIM_S sim seconds, for each of --seeds')
    parser.add_argument('--seeds', type=int, nargs='+', default=[3],
                        help="the sim world's seeds of --observation runs")
    parser.add_argument('--repeat', type=int, default=1, help='runs of each cell')
    parser.add_argument('--partition', type=float, default=30.0)
    parser.add_argument('--window', type=float, default=20.0)
    parser.add_argument('--domain', type=int, default=173)
    parser.add_argument('--out', default=os.path.join(HERE, 'results', 'radio_hosts.json'))
    parser.add_argument('--table', action='store_true',
                        help='only print the reference table of --out: the last row of each '
                        'configuration (docs/deployment.md)')
    parser.add_argument('--all', action='store_true',
                        help='with --table: every row of --out, not only the last of each')
    parser.add_argument('--rmw', default='', choices=('', 'rmw_fastrtps_cpp',
                                                      'rmw_cyclonedds_cpp'),
                        help='the RMW (rmw_cyclonedds_cpp: built onto the venv by '
                        "../shared/rmw-cyclonedds); '': the environment's")
    args = parser.parse_args()
    if args.table:
        with open(args.out, encoding='utf-8') as results:
            found = [json.loads(line) for line in results if line.strip()]
        print(table(found if args.all else latest(found)))
        observations = observation_table(found)
        if observations:
            print('\n' + observations)
        return 0
    reason = hostlib.unavailable_reason()
    if reason:
        print(f'cannot run: {reason}', file=sys.stderr)
        return 1
    base_env = dict(os.environ)
    if args.rmw == 'rmw_cyclonedds_cpp':
        base_env = cyclone_environment(base_env)
    if args.rmw:
        base_env['RMW_IMPLEMENTATION'] = args.rmw
    rows = []
    for size in args.sizes:
        for variant in args.variants:
            for limit in args.limits:
                log_dir = tempfile.mkdtemp(prefix=f'radio_{size}_')
                env = dict(base_env, ROS_DOMAIN_ID=str(args.domain),
                           ROS_HOME=os.path.join(log_dir, 'home'),
                           ROS_LOG_DIR=os.path.join(log_dir, 'home', 'log'),
                           PYTHONUNBUFFERED='1', RCUTILS_COLORIZED_OUTPUT='0')
                runs = [(seed, r) for seed in args.seeds for r in range(args.repeat)] \
                    if args.observation > 0.0 else [(None, r) for r in range(args.repeat)]
                for seed, _ in runs:
                    if seed is not None:
                        row = observation_run(size, variant, limit, args.observation, env,
                                              log_dir, seed)
                    else:
                        row = one_run(size, variant, limit, args.heal, args.window,
                                      args.partition, env, log_dir)
                    row['logs'] = log_dir
                    rows.append(row)
                    with open(args.out, 'a', encoding='utf-8') as out:
                        out.write(json.dumps(row) + '\n')
                    print(json.dumps(row), flush=True)
    print(table(rows))
    if observation_table(rows):
        print('\n' + observation_table(rows))
    return 0


if __name__ == '__main__':
    sys.exit(main())
