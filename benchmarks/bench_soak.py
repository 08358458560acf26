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
Soak: the simulated team over real DDS for a long simulated time, with peer churn.

    python benchmarks/bench_soak.py              # short: 180 sim s at 4x (make soak)
    python benchmarks/bench_soak.py --long       # 1800 sim s (30 min) at 4x
    python benchmarks/bench_soak.py --sim-seconds 600 --rtf 6 --out benchmarks/results/soak

The sim world (3 robots, 12 targets) and three `robot` processes on sim time, in their own
ROS domain. This process watches them and churns fake teammates: every `churn` wall seconds
a peer /peerN appears (team/pose + team/targets at 2 Hz, inside the world) for `peer_life`
s and leaves the graph again. It reports

* RSS slope of every process (least squares over samples every 5 s after a warm-up), in
  MB per simulated hour and per wall hour;
* subscriptions in the graph (summed over all topics) after the warm-up and at the end,
  when the last peer has been gone for peer_timeout + discovery (team-topic ones apart);
* timer drift: robot1's odometry/filtered (20 Hz by its sim-time timer, received reliably):
  mean period / 0.05 s and the longest gap (sim s), and the real-time factor achieved (a
  process that cannot keep up skips timer ticks: rclpy timers do not catch up);
* the Observation (the sim's /sim/observation at the end) and whether every process lived.

The real-time factor asked for may not be reached on a loaded machine: the sim world then
runs slower, and the achieved factor is reported.
"""

import argparse
import json
import os
import statistics
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, 'test'))
sys.path.insert(0, ROOT)


def rss_mb(pid: int) -> float:
    """Return the resident set size of pid in MB (nan if it is gone)."""
    try:
        with open(f'/proc/{pid}/status', encoding='ascii') as status:
            for line in status:
                if line.startswith('VmRSS:'):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return float('nan')


def slope(xs, ys) -> float:
    """Return the least-squares slope of ys over xs (nan with fewer than 3 points)."""
    pts = [(x, y) for x, y in zip(xs, ys) if y == y]
    if len(pts) < 3:
        return float('nan')
    mx = statistics.mean(x for x, _ in pts)
    my = statistics.mean(y for _, y in pts)
    den = sum((x - mx) ** 2 for x, _ in pts)
    return sum((x - mx) * (y - my) for x, y in pts) / den if den else float('nan')


def soak(sim_seconds: float, rtf: float, churn: float, peer_life: float,
         warmup: float = 30.0, robots: int = 3, seed: int = 5,
         wall_budget: float = 0.0) -> dict:
    """Run the soak; return the measurements."""
    from geometry_msgs.msg import Pose, PoseArray, PoseWithCovarianceStamped
    from nav_msgs.msg import Odometry
    import rclpy
    from rclpy.qos import QoSProfile, QoSReliabilityPolicy
    from region_tracking.ros.qos import RELIABLE_QOS
    from region_tracking.tools.sim_team import robot_command, robot_names, sim_command
    from ros_harness import RosEnv
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import Float64

    env = RosEnv()
    os.environ.update(env.env)
    names = robot_names(robots)
    procs = {'sim_world': env.start(sim_command(names, 12, seed, rtf), name='sim_world')}
    for name in names:
        procs[name] = env.start(robot_command(name, 'global_max', ['peer_timeout:=3.0']),
                                name=name)
    rclpy.init()
    node = rclpy.create_node('soak_monitor', start_parameter_services=False)
    state = {'clock': None, 'obs': None, 'stamps': []}

    def on_clock(msg):
        state['clock'] = msg.clock.sec + msg.clock.nanosec * 1e-9

    def on_obs(msg):
        state['obs'] = float(msg.data)

    def on_odom(msg):
        state['stamps'].append(msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9)

    node.create_subscription(Clock, '/clock', on_clock, 10)
    node.create_subscription(Float64, '/sim/observation', on_obs, RELIABLE_QOS)
    deep = QoSProfile(depth=500, reliability=QoSReliabilityPolicy.RELIABLE)
    node.create_subscription(Odometry, f'/{names[0]}/odometry/filtered', on_odom, deep)
    executor = rclpy.executors.SingleThreadedExecutor()
    executor.add_node(node)

    def spin(seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.05)

    def subscriptions():
        total = team = 0
        for topic, _ in node.get_topic_names_and_types():
            count = node.count_subscribers(topic)
            total += count
            team += count if '/team/' in topic else 0
        return total, team

    samples = {name: [] for name in list(procs) + ['soak_monitor']}
    times, sim_times = [], []
    peers, churned = [], 0
    result = {'sim_seconds': sim_seconds, 'rtf_asked': rtf, 'robots': robots, 'seed': seed}
    wall0 = time.monotonic()
    try:
        deadline = time.monotonic() + 180.0
        while state['clock'] is None or state['clock'] < warmup:
            spin(0.5)
            if time.monotonic() > deadline:
                raise RuntimeError('the team did not start')
        result['subscriptions_start'], result['team_subscriptions_start'] = subscriptions()
        start_wall, start_sim = time.monotonic(), state['clock']
        state['stamps'].clear()
        next_sample = next_churn = time.monotonic()
        budget = wall_budget or 4.0 * sim_seconds / max(rtf, 0.1) + 600.0
        while state['clock'] < start_sim + sim_seconds:
            now = time.monotonic()
            if now - start_wall > budget:
                result['note'] = 'wall-time budget exhausted'
                break
            if now >= next_churn:
                next_churn = now + churn
                name = f'/peer{churned}'
                churned += 1
                peers.append([now + peer_life, name,
                              node.create_publisher(PoseWithCovarianceStamped,
                                                    f'{name}/team/pose', RELIABLE_QOS),
                              node.create_publisher(PoseArray, f'{name}/team/targets',
                                                    RELIABLE_QOS)])
            for peer in list(peers):
                until, name, pose_pub, targets_pub = peer
                if now >= until:
                    node.destroy_publisher(pose_pub)
                    node.destroy_publisher(targets_pub)
                    peers.remove(peer)
                    continue
                msg = PoseWithCovarianceStamped()
                msg.header.frame_id = 'map'
                msg.header.stamp = node.get_clock().now().to_msg()
                msg.pose.pose.position.x, msg.pose.pose.position.y = 45.0, 45.0
                msg.pose.pose.orientation.w = 1.0
                pose_pub.publish(msg)
                targets = PoseArray()
                targets.header = msg.header
                target = Pose()
                target.position.x, target.position.y = 44.0, 46.0
                target.orientation.w = 1.0
                targets.poses.append(target)
                targets_pub.publish(targets)
            if now >= next_sample:
                next_sample = now + 5.0
                times.append(now - start_wall)
                sim_times.append(state['clock'] - start_sim)
                for name, proc in procs.items():
                    samples[name].append(rss_mb(proc.popen.pid))
                samples['soak_monitor'].append(rss_mb(os.getpid()))
            spin(0.5)
        wall, simulated = time.monotonic() - start_wall, state['clock'] - start_sim
        stamps = list(state['stamps'])
        for _, _, pose_pub, targets_pub in peers:
            node.destroy_publisher(pose_pub)
            node.destroy_publisher(targets_pub)
        peers.clear()
        spin(8.0)     # peer_timeout 3 s + discovery + unsubscription
        result['subscriptions_end'], result['team_subscriptions_end'] = subscriptions()
        result.update({'wall_s': wall, 'sim_s': simulated, 'rtf': simulated / wall,
                       'peers_churned': churned, 'observation': state['obs'],
                       'alive': {n: p.alive() for n, p in procs.items()}})
        periods = [b - a for a, b in zip(stamps[:-1], stamps[1:]) if b > a]
        result['odom_period_ratio'] = (statistics.mean(periods) / 0.05) if periods else None
        result['odom_max_gap_s'] = max(periods) if periods else None
        result['rss'] = {}
        for name, values in samples.items():
            per_wall = slope([t / 3600.0 for t in times], values)
            per_sim = slope([t / 3600.0 for t in sim_times], values)
            result['rss'][name] = {'start_mb': values[0] if values else None,
                                   'end_mb': values[-1] if values else None,
                                   'slope_mb_per_sim_h': per_sim,
                                   'slope_mb_per_wall_h': per_wall}
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
        env.close()
        result['total_wall_s'] = time.monotonic() - wall0
    return result


def rows(result: dict) -> list:
    """Return benchmark rows of a soak result."""
    out = []
    for name, r in result.get('rss', {}).items():
        value = r['slope_mb_per_sim_h']
        out.append({'name': f'soak RSS slope {name}', 'value': round(value, 2),
                    'unit': 'MB per sim h', 'goal': '< 5', 'met': abs(value) < 5.0,
                    'note': f"{r['start_mb']:.1f} -> {r['end_mb']:.1f} MB; "
                            f"{r['slope_mb_per_wall_h']:.2f} MB per wall h"})
    out.append({'name': 'soak subscriptions before/after', 'value':
                f"{result.get('subscriptions_start')} -> {result.get('subscriptions_end')}",
                'unit': 'count', 'goal': 'equal',
                'met': result.get('subscriptions_start') == result.get('subscriptions_end'),
                'note': f"team topics {result.get('team_subscriptions_start')} -> "
                        f"{result.get('team_subscriptions_end')}; "
                        f"{result.get('peers_churned')} peers churned"})
    ratio = result.get('odom_period_ratio')
    out.append({'name': 'soak timer drift (odometry/filtered period / 0.05 s)',
                'value': round(ratio, 4) if ratio else None, 'unit': 'ratio',
                'goal': '1 +- 0.02', 'met': bool(ratio and abs(ratio - 1.0) <= 0.02),
                'note': f"longest gap {result.get('odom_max_gap_s')} sim s; rtf "
                        f"{result.get('rtf', float('nan')):.2f} of {result['rtf_asked']}"})
    out.append({'name': 'soak Observation', 'value': result.get('observation'), 'unit': '%',
                'goal': '-', 'met': all(result.get('alive', {}).values()) and
                bool(result.get('alive')),
                'note': f"{result.get('sim_s', 0):.0f} of {result['sim_seconds']:.0f} sim s in "
                        f"{result.get('wall_s', 0):.0f} wall s; all alive: "
                        f"{result.get('alive')}; {result.get('note', '')}"})
    return out


def run() -> list:
    """Short soak for make bench (180 sim s)."""
    return rows(soak(180.0, 4.0, churn=10.0, peer_life=6.0))


def main() -> int:
    """Run the soak and print (and optionally write) the rows."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--long', action='store_true', help='1800 simulated s (30 min)')
    parser.add_argument('--sim-seconds', type=float, default=None)
    parser.add_argument('--rtf', type=float, default=4.0)
    parser.add_argument('--churn', type=float, default=10.0, help='wall s between peers')
    parser.add_argument('--peer-life', type=float, default=6.0)
    parser.add_argument('--out', default=None, help='write JSON + markdown here (stem)')
    parser.add_argument('--wall-budget', type=float, default=0.0,
                        help='stop after this many wall s even if the sim time is not reached '
                             '(0: 4 x sim s / rtf + 600)')
    options = parser.parse_args()
    seconds = options.sim_seconds or (1800.0 if options.long else 180.0)
    result = soak(seconds, options.rtf, options.churn, options.peer_life,
                  wall_budget=options.wall_budget)
    table = rows(result)
    lines = ['| measurement | value | unit | goal | met | note |', '|---|---|---|---|---|---|']
    lines += [f"| {r['name']} | {r['value']} | {r['unit']} | {r['goal']} | {r['met']} | "
              f"{r['note']} |" for r in table]
    print('\n'.join(lines))
    if options.out:
        with open(options.out + '.json', 'w', encoding='utf-8') as out:
            json.dump(result, out, indent=1, default=str)
        with open(options.out + '.md', 'w', encoding='utf-8') as out:
            out.write('# Soak over DDS\n\n`python benchmarks/bench_soak.py '
                      + ' '.join(sys.argv[1:]) + '`\n\n' + '\n'.join(lines) + '\n')
    return 0


if __name__ == '__main__':
    sys.exit(main())
