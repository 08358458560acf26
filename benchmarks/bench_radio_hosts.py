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

Variants: ``before`` (unicast, tracker_adapter broadcast_rate 5 Hz, the defaults before this
benchmark), ``multicast`` (team topics by multicast: tools/team_multicast_profile.py),
``multicast+2.5Hz`` (also broadcast_rate 2.5 Hz, config/tracker_adapter.yaml's value now:
the timer then only fills silences of the 5 Hz detections instead of adding reports).

    sudo python benchmarks/bench_radio_hosts.py [--sizes 2 4 6 9] [--variants before multicast]
        [--limits ''] [--heal] [--window 20] [--out benchmarks/radio_hosts.json] [--table]

Results are appended to --out (JSON lines) and the table printed (markdown). Not CI; heavy:
run with nice on a quiet machine; numbers depend on the sim running at real time (the run
reports the sim's real-time factor over the window).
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

#: name: (robot parameters, team topics by multicast). broadcast_rate is given explicitly:
#: 5 Hz was the default before, 2.5 Hz is now config/tracker_adapter.yaml's value.
VARIANTS = {
    'before': (['broadcast_rate:=5.0'], False),
    'multicast': (['broadcast_rate:=5.0'], True),
    'multicast+2.5Hz': (['broadcast_rate:=2.5'], True),
}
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
    params, multicast = VARIANTS[variant]
    names = robot_names(size)
    result = {'robots': size, 'variant': variant, 'limit': limit or 'none',
              'window_s': window, 'load_before': os.getloadavg()[0]}
    with hostlib.Hosts(names, sim=True) as hosts:
        profile = (write_profile(os.path.join(log_dir, 'team_profile.xml'), names,
                                 int(env['ROS_DOMAIN_ID'])) if multicast else None)
        team = HostTeam(hosts, env, log_dir, robot_params=[f'peer_timeout:={PEER_TIMEOUT}']
                        + params, team_profile=profile)
        try:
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
                hosts.environment('sim', env), os.path.join(log_dir, 'observed.log'))
            clock = LoggedProcess('clock', hosts['sim'], [
                sys.executable, '-m', 'region_tracking.tools.topic', 'echo', '/clock',
                'rosgraph_msgs/msg/Clock'], hosts.environment('sim', env),
                os.path.join(log_dir, 'clock.log'))
            team.processes['observed'], team.processes['clock'] = count, clock
            t0 = time.monotonic()
            team.wait_heard(300.0, names[:-1])
            result['startup_s'] = round(time.monotonic() - t0, 1)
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
            time.sleep(10.0)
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


def table(rows: list) -> str:
    """Return the rows as a markdown table."""
    head = ('| robots | variant | limit | sent B/s mean (discovery / data), max | data sent '
            'per sim s | received B/s mean | join s (from process start) | re-merge s | all '
            'plan for the team | forgotten | dropped pkts | Observation % | rtf |')
    lines = [head, '|' + '---|' * 13]
    for r in rows:
        if 'error' in r and 'sent_mean' not in r:
            lines.append(f"| {r['robots']} | {r['variant']} | {r['limit']} | failed: "
                         f"{r['error'][:80]} |" + ' |' * 9)
            continue
        lines.append(
            f"| {r['robots']} | {r['variant']} | {r['limit']} | {r['sent_mean']} "
            f"({r['sent_discovery_mean']} / {r['sent_data_mean']}), {r['sent_max']} | "
            f"{r.get('sent_data_per_sim_s', '')} | {r['received_mean']} | {r.get('join_s')}"
            + (f" ({r['join_from_start_s']})" if 'join_from_start_s' in r else '') +
            f" | {r.get('remerge_s', '') if 'error' not in r else 'failed: ' + r['error'][:70]} | "
            f"{'yes' if r.get('all_plan_for_team') else 'no'} | "
            f"{r.get('forgotten_in_window')} | {r.get('dropped_packets')} | "
            f"{r.get('observation_pct')} | {r.get('real_time_factor')} |")
    return '\n'.join(lines)


def main() -> int:
    """Run the grid of the command line; append each result to --out."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--sizes', type=int, nargs='+', default=[2, 4, 6, 9])
    parser.add_argument('--variants', nargs='+', default=['before', 'multicast'],
                        choices=sorted(VARIANTS))
    parser.add_argument('--limits', nargs='+', default=[''],
                        help="rates like 256kbit ('' = no limit)")
    parser.add_argument('--heal', action='store_true', help='measure a partition and heal')
    parser.add_argument('--partition', type=float, default=30.0)
    parser.add_argument('--window', type=float, default=20.0)
    parser.add_argument('--domain', type=int, default=173)
    parser.add_argument('--out', default=os.path.join(HERE, 'radio_hosts.json'))
    parser.add_argument('--table', action='store_true',
                        help='only print the table of every result in --out')
    args = parser.parse_args()
    if args.table:
        with open(args.out, encoding='utf-8') as results:
            print(table([json.loads(line) for line in results if line.strip()]))
        return 0
    reason = hostlib.unavailable_reason()
    if reason:
        print(f'cannot run: {reason}', file=sys.stderr)
        return 1
    rows = []
    for size in args.sizes:
        for variant in args.variants:
            for limit in args.limits:
                log_dir = tempfile.mkdtemp(prefix=f'radio_{size}_')
                env = dict(os.environ, ROS_DOMAIN_ID=str(args.domain),
                           ROS_HOME=os.path.join(log_dir, 'home'),
                           ROS_LOG_DIR=os.path.join(log_dir, 'home', 'log'),
                           PYTHONUNBUFFERED='1', RCUTILS_COLORIZED_OUTPUT='0')
                row = one_run(size, variant, limit, args.heal, args.window, args.partition,
                              env, log_dir)
                row['logs'] = log_dir
                rows.append(row)
                with open(args.out, 'a', encoding='utf-8') as out:
                    out.write(json.dumps(row) + '\n')
                print(json.dumps(row), flush=True)
    print(table(rows))
    return 0


if __name__ == '__main__':
    sys.exit(main())
