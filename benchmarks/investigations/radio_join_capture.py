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
What a joining radio-mode robot sends, submessage by submessage (issue 32's discovery bytes).

Runs a radio-mode team of --size robots across hosts (benchmarks/bench_radio_hosts.py's
harness), starts benchmarks/radio_capture.py on the joining robot's radio link and on
robot1's just before the last robot starts, for --seconds (the join), then once more on
robot1 for --seconds in the steady state. Prints the three counts. Root; run alone.

    sudo python benchmarks/investigations/radio_join_capture.py --size 4 [--rmw ...]
        [--variant radio] [--seconds 15]
"""

import argparse
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(os.path.dirname(HERE)))
sys.path.insert(0, os.path.dirname(HERE))

import bench_radio_hosts as bench  # noqa: E402
from region_tracking.tools import hosts as hostlib  # noqa: E402
from region_tracking.tools.host_team import HostTeam  # noqa: E402
from region_tracking.tools.sim_team import robot_names  # noqa: E402

CAPTURE = os.path.join(os.path.dirname(HERE), 'radio_capture.py')


def capture(host: hostlib.Host, seconds: float) -> subprocess.Popen:
    """Start radio_capture.py on host's radio link (eth0) for seconds."""
    return host.popen([sys.executable, CAPTURE, 'eth0', str(seconds)], dict(os.environ),
                      stdout=subprocess.PIPE, text=True)


def main() -> int:
    """Run the team, capture the join and the steady state, print the counts."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--size', type=int, default=4)
    parser.add_argument('--variant', default='radio', choices=sorted(bench.VARIANTS))
    parser.add_argument('--seconds', type=float, default=15.0)
    parser.add_argument('--domain', type=int, default=174)
    parser.add_argument('--rmw', default='',
                        choices=('', 'rmw_fastrtps_cpp', 'rmw_cyclonedds_cpp'))
    parser.add_argument('--param', action='append', default=[],
                        help='an extra robot parameter (name:=value)')
    args = parser.parse_args()
    log_dir = tempfile.mkdtemp(prefix='radio_capture_')
    env = dict(os.environ, ROS_DOMAIN_ID=str(args.domain),
               ROS_HOME=os.path.join(log_dir, 'home'),
               ROS_LOG_DIR=os.path.join(log_dir, 'home', 'log'), PYTHONUNBUFFERED='1',
               RCUTILS_COLORIZED_OUTPUT='0')
    if args.rmw == 'rmw_cyclonedds_cpp':
        env = bench.cyclone_environment(env)
    spec = bench.VARIANTS[args.variant]
    names = robot_names(args.size)
    with hostlib.Hosts(names, sim=True) as hosts:
        team = HostTeam(hosts, env, log_dir, robot_params=[
            f'peer_timeout:={bench.PEER_TIMEOUT}'] + list(spec['params']) + args.param,
            static_peers=bool(spec.get('static')), radio=bool(spec.get('radio')))
        try:
            if spec.get('static'):
                hosts.drop_multicast()
            for name in names[:-1]:
                team.start_robot(name)
            team.start_sim()
            team.wait_heard(300.0, names[:-1])
            joining = capture(hosts[names[-1]], args.seconds)
            teammate = capture(hosts[names[0]], args.seconds)
            team.start_robot(names[-1])
            team.wait_heard(120.0)
            joined, heard = joining.communicate()[0], teammate.communicate()[0]
            steady = capture(hosts[names[0]], args.seconds).communicate()[0]
            sockets = hosts[names[0]].run('ss', '-uanp').stdout
        finally:
            team.stop_all()
    print(f'# {args.size} robots, {args.variant}, {env.get("RMW_IMPLEMENTATION") or "fastrtps"}'
          f', logs {log_dir}')
    print(f'## the joining robot ({names[-1]}) from its start\n{joined}')
    print(f'## a teammate ({names[0]}) over the same time\n{heard}')
    print(f'## the teammate ({names[0]}) after the join\n{steady}')
    print(f'## the UDP sockets of {names[0]}\n{sockets}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
