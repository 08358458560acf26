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
Several computers on one radio, on this machine: Linux network namespaces (root needed).

``Hosts(['robot1', 'robot2'], sim=True)`` makes one network namespace per computer and:

- **the radio**: a Linux bridge in a namespace of its own; every robot (and the ``base``
  station, if named) has one veth link ``eth0`` on it, address ``10.199.27.<11+k>/24``.
- **the sim wire** (``sim=True``): the sim world is a host of its own, wired to the robots by
  a second bridge (``wire0`` on the sim, ``10.199.100.1/24``; ``eth1`` on each robot,
  ``10.199.100.<11+k>``) whose robot ports are isolated: a robot reaches the sim there, never
  another robot (another robot's wire address is an ``unreachable`` route on each robot: see
  docs/deployment.md, "Addresses a teammate cannot reach"). It stands in for a real robot's
  local sensors, so the sensor stream never crosses the radio, radio faults leave it alone
  and it is counted apart. (One address for
  the sim: Fast DDS keeps at most 4 unicast locators of a remote participant, so a sim with
  one address per robot was unreachable from the fifth robot on.)
- a private ``/dev/shm`` per host: a tmpfs in a mount namespace kept by a small holder
  process, so Fast DDS between hosts must use UDP, while processes of one host share memory.

The addresses exist only inside these namespaces; no host has a default route, so nothing
leaves them, and IPv6 is off in them (DDS here is UDPv4). Every link egress has an htb root:
class 1:1 is the link (:meth:`Hosts.limit` sets its rate) with three leaves that count what
crosses it, by UDP destination port: 1:20 RTPS discovery (the metatraffic ports, even
offsets of the RTPS port formula 7400 + 250 domain + offset), 1:30 RTPS user data (odd
offsets), 1:10 anything else (:meth:`Hosts.radio_counts`). Class 1:99 (8 bit/s, a pfifo of
limit 0 that drops whatever it is given) receives, once :meth:`Hosts.drop_multicast` adds a
u32 filter for 224.0.0.0/4, every multicast packet (this kernel has no tc drop action, and
``ip link ... multicast off`` does not stop Fast DDS). :meth:`Host.popen` starts a program on
a host; :meth:`Hosts.environment` gives it ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET (and
ROS_STATIC_PEERS). :meth:`Hosts.close` (also a context manager exit and an atexit hook)
kills every process in the namespaces and deletes them with their links; :func:`sweep`
removes what a killed run left (names start with :data:`PREFIX` and the owner's pid).
"""

from __future__ import annotations

import atexit
import os
import re
import signal
import subprocess
import time
from typing import Iterable, Optional, Sequence

PREFIX = 'rrhost'
RADIO_NET = '10.199.27'
WIRE_NET = '10.199.100'
#: The rate of a link nobody limited.
UNLIMITED = '10gbit'
#: htb leaves: other traffic, RTPS discovery (metatraffic ports), RTPS user data.
OTHER, DISCOVERY, DATA = '1:10', '1:20', '1:30'
LEAVES = (OTHER, DISCOVERY, DATA)
_COUNTER = [0]


class HostsUnavailable(RuntimeError):
    """Network namespaces cannot be made here (not root, no ip/tc/nsenter/unshare, ...)."""


def _port(port: Optional[str], host: str) -> str:
    """Return a host's bridge port name; raise if the host has none (not wired yet)."""
    if port is None:
        raise HostsUnavailable(f'{host} has no port on the bridge')
    return port


def _run(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    return subprocess.run(list(args), check=check, capture_output=True, text=True, timeout=30)


def _ip(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    return _run('ip', *args, check=check)


def unavailable_reason() -> Optional[str]:
    """Return why namespaces cannot be made on this machine, or None if they can."""
    if os.geteuid() != 0:
        return 'network namespaces need root'
    for tool in ('ip', 'tc', 'nsenter', 'unshare'):
        if not any(os.access(os.path.join(d, tool), os.X_OK)
                   for d in os.environ.get('PATH', '/usr/sbin:/usr/bin').split(':') +
                   ['/usr/sbin', '/sbin']):
            return f'{tool} not found'
    probe = f'{PREFIX}{os.getpid()}probe'
    try:
        made = _ip('netns', 'add', probe, check=False)
        if made.returncode != 0:
            return f'ip netns add failed: {made.stderr.strip()}'
        bridge = _ip('-n', probe, 'link', 'add', 'br0', 'type', 'bridge', check=False)
        if bridge.returncode != 0:
            return f'no Linux bridge: {bridge.stderr.strip()}'
        _ip('-n', probe, 'link', 'set', 'br0', 'up')
        htb = _run('tc', '-n', probe, 'qdisc', 'add', 'dev', 'br0', 'root', 'handle', '1:',
                   'htb', check=False)
        if htb.returncode != 0:
            return f'no htb qdisc: {htb.stderr.strip()}'
    except (OSError, subprocess.SubprocessError) as error:
        return f'namespace probe failed: {error}'
    finally:
        _ip('netns', 'del', probe, check=False)
    return None


def _no_ipv6(ns: str) -> None:
    """Switch IPv6 off in ns (DDS here is UDPv4; no neighbour discovery in the byte counts)."""
    _run('ip', 'netns', 'exec', ns, 'sysctl', '-q', '-w', 'net.ipv6.conf.all.disable_ipv6=1',
         'net.ipv6.conf.default.disable_ipv6=1', check=False)


def parse_rate(rate: str) -> float:
    """Return tc's rate string ('256kbit', '1mbit', '64000bit') in bit/s."""
    match = re.fullmatch(r'(\d+(?:\.\d+)?)\s*([kmg]?)bit', rate.strip().lower())
    if not match:
        raise ValueError(f'rate must be like 256kbit or 1mbit, got {rate!r}')
    return float(match.group(1)) * {'': 1.0, 'k': 1e3, 'm': 1e6, 'g': 1e9}[match.group(2)]


def _alive(pid: int) -> bool:
    """Return True while pid runs (a zombie, killed but not yet reaped, counts as gone)."""
    try:
        with open(f'/proc/{pid}/stat', encoding='ascii', errors='replace') as stat:
            return stat.read().rsplit(')', 1)[1].split()[0] not in ('Z', 'X')
    except (OSError, IndexError):
        return False


def _netns_pids(ns: str) -> list[int]:
    out = _ip('netns', 'pids', ns, check=False).stdout
    return [int(p) for p in out.split() if p.isdigit()]


def _delete_netns(ns: str) -> None:
    for pid in _netns_pids(ns):
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass
    _ip('netns', 'del', ns, check=False)


def sweep() -> list[str]:
    """Delete namespaces of this module whose owning process is gone; return their names."""
    out = _ip('netns', 'list', check=False).stdout
    gone = []
    for line in out.splitlines():
        name = line.split()[0] if line.split() else ''
        match = re.match(rf'^{PREFIX}(\d+)x', name)
        if match and not _alive(int(match.group(1))):
            _delete_netns(name)
            gone.append(name)
    return gone


class Host:
    """One computer: its namespace, addresses and the holder of its private /dev/shm."""

    def __init__(self, hosts: 'Hosts', name: str, netns: str) -> None:
        self.hosts = hosts
        self.name = name
        self.netns = netns
        self.radio_address: Optional[str] = None     # robots and the base station
        self.wire_addresses: dict[str, str] = {}     # peer host -> own address on that wire
        self.holder: Optional[subprocess.Popen] = None
        self.links: list[str] = []                   # own interfaces (eth0, eth1 / wire0)
        self.radio_port: Optional[str] = None        # its ports on the bridges
        self.wire_port: Optional[str] = None

    def boot(self) -> None:
        """Start the holder: a fresh mount namespace with a fresh tmpfs on /dev/shm."""
        self.holder = subprocess.Popen(
            ['ip', 'netns', 'exec', self.netns, 'unshare', '--mount', '--propagation',
             'private', 'sh', '-c',
             'mount -t tmpfs -o size=512m,mode=1777 tmpfs /dev/shm && echo ready '
             '&& exec sleep 86400'],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
            text=True)
        assert self.holder.stdout is not None    # stdout=PIPE
        line = self.holder.stdout.readline().strip()
        if line != 'ready':
            raise HostsUnavailable(f'private /dev/shm for {self.name} failed: {line}')

    def prefix(self, cwd: Optional[str] = None) -> list[str]:
        """Return the command prefix that runs a program on this host."""
        if self.holder is None:
            raise HostsUnavailable(f'{self.name} is not booted')
        return ['nsenter', '-t', str(self.holder.pid), '-n', '-m',
                f'--wd={cwd or os.getcwd()}', '--']

    def pids(self) -> list[int]:
        """Return the pids of every process on this host (the holder included)."""
        return _netns_pids(self.netns)

    def kill_all(self) -> int:
        """Kill every process of this host (a power cut); return how many were killed."""
        pids = list(self.pids())
        for pid in pids:
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline and any(_alive(p) for p in pids):
            time.sleep(0.05)
        if self.holder is not None:
            self.holder.wait(timeout=10)
            if self.holder.stdout is not None:
                self.holder.stdout.close()
            self.holder = None
        return len(pids)

    def reboot(self) -> int:
        """Kill every process of this host and give it an empty /dev/shm; return kills."""
        killed = self.kill_all()
        self.boot()
        return killed

    def run(self, *args: str) -> subprocess.CompletedProcess:
        """Run a short command (ip, tc, cat) in this host's network namespace."""
        return _run('ip', 'netns', 'exec', self.netns, *args)

    def popen(self, argv: Sequence[str], env: dict, cwd: Optional[str] = None,
              **kwargs) -> subprocess.Popen:
        """
        Start argv on this host (its network, its /dev/shm) with env; return the Popen.

        nsenter execs argv in place (no fork), so the Popen's pid is the program's own and
        signals sent to it reach the program.
        """
        if self.holder is None:
            raise RuntimeError(f'host {self.name} is down (kill_all without boot)')
        return subprocess.Popen(self.prefix(cwd) + list(argv), env=env, cwd=cwd,
                                stdin=subprocess.DEVNULL, **kwargs)


class Hosts:
    """The namespaces of one test or run; see the module docstring."""

    def __init__(self, robots: Sequence[str], sim: bool = True, base: bool = False) -> None:
        reason = unavailable_reason()
        if reason:
            raise HostsUnavailable(reason)
        sweep()
        _COUNTER[0] += 1
        self.tag = f'{PREFIX}{os.getpid()}x{_COUNTER[0]}'
        self.robots = list(robots)
        self.radio_ns = f'{self.tag}-radio'
        self.hosts: dict[str, Host] = {}
        self._closed = False
        atexit.register(self.close)
        try:
            self._make(sim, base)
        except BaseException:
            self.close()
            raise

    def __enter__(self) -> 'Hosts':
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __getitem__(self, name: str) -> Host:
        return self.hosts[name]

    # construction --------------------------------------------------------------------------
    def _add_host(self, name: str) -> Host:
        host = Host(self, name, f'{self.tag}-{name}')
        _ip('netns', 'add', host.netns)
        _no_ipv6(host.netns)
        _ip('-n', host.netns, 'link', 'set', 'lo', 'up')
        self.hosts[name] = host
        return host

    def _veth(self, ns_a: str, name_a: str, ns_b: str, name_b: str) -> None:
        _ip('link', 'add', name_a, 'netns', ns_a, 'type', 'veth', 'peer', 'name', name_b,
            'netns', ns_b)
        for ns, dev in ((ns_a, name_a), (ns_b, name_b)):
            _ip('-n', ns, 'link', 'set', dev, 'up')
            self._shaper(ns, dev)

    @staticmethod
    def _shaper(ns: str, dev: str) -> None:
        """Give dev's egress the htb tree of the module docstring (nothing limited yet)."""
        tc = ('tc', '-n', ns)
        _run(*tc, 'qdisc', 'add', 'dev', dev, 'root', 'handle', '1:', 'htb', 'default', '10',
             'r2q', '100000')
        _run(*tc, 'class', 'add', 'dev', dev, 'parent', '1:', 'classid', '1:1', 'htb',
             'rate', UNLIMITED, 'quantum', '60000')
        for leaf in LEAVES:
            _run(*tc, 'class', 'add', 'dev', dev, 'parent', '1:1', 'classid', leaf, 'htb',
                 'rate', '8kbit', 'ceil', UNLIMITED, 'quantum', '1500')
        _run(*tc, 'class', 'add', 'dev', dev, 'parent', '1:', 'classid', '1:99', 'htb',
             'rate', '8bit', 'ceil', '8bit', 'burst', '1', 'cburst', '1', 'quantum', '1500')
        _run(*tc, 'qdisc', 'add', 'dev', dev, 'parent', '1:99', 'handle', '99:', 'pfifo',
             'limit', '0')
        # RTPS ports (7400 + 250 domain + offset): metatraffic (discovery) offsets are even,
        # user data offsets odd, whatever the domain and participant id.
        for parity, leaf in ((0, DISCOVERY), (1, DATA)):
            _run(*tc, 'filter', 'add', 'dev', dev, 'parent', '1:', 'protocol', 'ip',
                 'prio', '2', 'u32', 'match', 'ip', 'protocol', '17', '0xff',
                 'match', 'ip', 'dport', str(parity), '0x0001', 'flowid', leaf)

    def _make(self, sim: bool, base: bool) -> None:
        _ip('netns', 'add', self.radio_ns)
        _no_ipv6(self.radio_ns)
        _ip('-n', self.radio_ns, 'link', 'add', 'br0', 'type', 'bridge')
        _ip('-n', self.radio_ns, 'link', 'set', 'br0', 'up')
        radio_members = (['base'] if base else []) + self.robots
        for k, name in enumerate(radio_members):
            host = self._add_host(name)
            port = f'r{k}'
            self._veth(host.netns, 'eth0', self.radio_ns, port)
            _ip('-n', self.radio_ns, 'link', 'set', port, 'master', 'br0')
            host.radio_address = f'{RADIO_NET}.{11 + k}'
            host.radio_port = port
            host.links.append('eth0')
            _ip('-n', host.netns, 'addr', 'add', f'{host.radio_address}/24', 'dev', 'eth0')
            _ip('-n', host.netns, 'route', 'add', '224.0.0.0/4', 'dev', 'eth0')
        if sim:
            world = self._add_host('sim')
            _ip('-n', self.radio_ns, 'link', 'add', 'br1', 'type', 'bridge')
            _ip('-n', self.radio_ns, 'link', 'set', 'br1', 'up')
            self._veth(world.netns, 'wire0', self.radio_ns, 'wsim')
            _ip('-n', self.radio_ns, 'link', 'set', 'wsim', 'master', 'br1')
            world.wire_port = 'wsim'
            world.links.append('wire0')
            _ip('-n', world.netns, 'addr', 'add', f'{WIRE_NET}.1/24', 'dev', 'wire0')
            _ip('-n', world.netns, 'route', 'add', '224.0.0.0/4', 'dev', 'wire0')
            for k, name in enumerate(self.robots):
                robot = self.hosts[name]
                port = f'w{k}'
                self._veth(robot.netns, 'eth1', self.radio_ns, port)
                _ip('-n', self.radio_ns, 'link', 'set', port, 'master', 'br1')
                # an isolated port reaches the sim's port only, never another robot's
                _ip('-n', self.radio_ns, 'link', 'set', 'dev', port, 'type', 'bridge_slave',
                    'isolated', 'on')
                robot.wire_port = port
                robot.links.append('eth1')
                world.wire_addresses[name] = f'{WIRE_NET}.1'
                robot.wire_addresses['sim'] = f'{WIRE_NET}.{11 + k}'
                _ip('-n', robot.netns, 'addr', 'add', f'{WIRE_NET}.{11 + k}/24', 'dev', 'eth1')
            # Another robot's wire address is on-link but never answers ARP (isolated
            # ports): Fast DDS's blocking UDP sends to it (every teammate announces it) would
            # fill the socket's send buffer while ARP waits, and stall the whole process.
            # A real robot has no route to a teammate's sensor link: say so at once.
            for name in self.robots:
                for other in self.robots:
                    if other != name:
                        _ip('-n', self.hosts[name].netns, 'route', 'add', 'unreachable',
                            self.hosts[other].wire_addresses['sim'] + '/32')
        for host in self.hosts.values():
            host.boot()

    # faults and limits ---------------------------------------------------------------------
    def radio_link(self, name: str, up: bool) -> None:
        """Bring robot name's radio link down (out of range) or up again, at the bridge."""
        host = self.hosts[name]
        _ip('-n', self.radio_ns, 'link', 'set', _port(host.radio_port, name),
            'up' if up else 'down')

    def wire_links(self, name: str, up: bool) -> None:
        """Bring every sim wire of host name (the sim or a robot) down or up."""
        host = self.hosts[name]
        for dev in host.links:
            if dev != 'eth0':
                _ip('-n', host.netns, 'link', 'set', dev, 'up' if up else 'down')
        if name == 'sim' and up:
            _ip('-n', host.netns, 'route', 'replace', '224.0.0.0/4', 'dev', 'wire0')

    def _egresses(self, radio_only: bool) -> Iterable[tuple[str, str]]:
        for host in self.hosts.values():
            for dev in host.links:
                if dev == 'eth0' or not radio_only:
                    yield host.netns, dev
        for host in self.hosts.values():
            if host.radio_address:
                yield self.radio_ns, _port(host.radio_port, host.name)
            if host.wire_port and not radio_only:
                yield self.radio_ns, host.wire_port

    def drop_multicast(self, radio_only: bool = False) -> None:
        """Send every multicast packet on every link (or the radio only) to the 8 bit/s class."""
        for ns, dev in self._egresses(radio_only):
            _run('tc', '-n', ns, 'filter', 'add', 'dev', dev, 'parent', '1:', 'protocol', 'ip',
                 'prio', '1', 'u32', 'match', 'ip', 'dst', '224.0.0.0/4', 'flowid', '1:99')

    def multicast_counts(self) -> tuple[int, int]:
        """Return (packets sent, packets dropped) of the multicast class over every link."""
        sent = dropped = 0
        for ns, dev in self._egresses(False):
            out = _run('tc', '-n', ns, '-s', 'class', 'show', 'dev', dev, 'classid', '1:99',
                       check=False).stdout
            match = re.search(r'Sent (\d+) bytes (\d+) pkt \(dropped (\d+)', out)
            if match:
                sent += int(match.group(2))
                dropped += int(match.group(3))
        return sent, dropped

    def limit(self, rate: Optional[str], names: Optional[Sequence[str]] = None,
              queue: float = 0.4, received: bool = False) -> None:
        """
        Limit what each robot sends on its radio to rate ('256kbit'; None lifts the limit).

        A robot's share of the radio's airtime: the egress of its eth0, and with received
        also what its bridge port delivers to it. The link class 1:1 and its leaves get rate
        as their ceiling: an htb token bucket (burst of 8 kB), with a byte FIFO per leaf of
        queue seconds at that rate (at least 4 packets), as a radio's transmit buffer; what
        overflows it is dropped (counted in :meth:`radio_counts`).
        """
        for name in names or self.robots:
            host = self.hosts[name]
            links = [(host.netns, 'eth0')] + ([(self.radio_ns, _port(host.radio_port, name))]
                                              if received else [])
            for ns, dev in links:
                tc = ('tc', '-n', ns)
                ceil = rate or UNLIMITED
                _run(*tc, 'class', 'change', 'dev', dev, 'parent', '1:', 'classid', '1:1',
                     'htb', 'rate', ceil, 'ceil', ceil, 'burst', '8kb', 'cburst', '8kb')
                for k, leaf in enumerate(LEAVES):
                    _run(*tc, 'class', 'change', 'dev', dev, 'parent', '1:1', 'classid', leaf,
                         'htb', 'rate', '8kbit', 'ceil', ceil, 'burst', '8kb', 'cburst',
                         '8kb', 'quantum', '1500')
                    handle = f'{10 * (k + 1)}:'
                    if rate is None:
                        _run(*tc, 'qdisc', 'del', 'dev', dev, 'parent', leaf, check=False)
                    else:
                        size = max(int(parse_rate(rate) / 8.0 * queue), 4 * 1514)
                        _run(*tc, 'qdisc', 'replace', 'dev', dev, 'parent', leaf,
                             'handle', handle, 'bfifo', 'limit', str(size))

    def class_counts(self, ns: str, dev: str) -> dict[str, tuple[int, int, int]]:
        """Return {classid: (bytes, packets, dropped)} of one link egress's htb classes."""
        out = _run('tc', '-n', ns, '-s', 'class', 'show', 'dev', dev, check=False).stdout
        counts = {}
        for block in re.split(r'\n(?=class )', out):
            head = re.match(r'class htb (\S+)', block)
            sent = re.search(r'Sent (\d+) bytes (\d+) pkt \(dropped (\d+)', block)
            if head and sent:
                counts[head.group(1)] = (int(sent.group(1)), int(sent.group(2)),
                                         int(sent.group(3)))
        return counts

    def radio_counts(self, name: str) -> dict[str, dict[str, tuple[int, int, int]]]:
        """
        Return robot name's radio traffic by kind: {'sent'|'received': {kind: counts}}.

        kind is 'discovery', 'data' or 'other' (the htb leaves), counts (bytes, packets,
        dropped) since the link was made; bytes are frames with their Ethernet header. Sent
        is the egress of the robot's eth0, received the egress of its bridge port.
        """
        host = self.hosts[name]
        kinds = {OTHER: 'other', DISCOVERY: 'discovery', DATA: 'data'}
        result = {}
        for way, (ns, dev) in (('sent', (host.netns, 'eth0')),
                               ('received', (self.radio_ns, _port(host.radio_port, name)))):
            counts = self.class_counts(ns, dev)
            result[way] = {kind: counts.get(leaf, (0, 0, 0)) for leaf, kind in kinds.items()}
        return result

    def link_bytes(self, name: str) -> dict[str, tuple[int, int]]:
        """Return {interface: (tx bytes, rx bytes)} of host name's links."""
        host = self.hosts[name]
        out = {}
        for dev in host.links:
            values = []
            for kind in ('tx_bytes', 'rx_bytes'):
                values.append(int(host.run('cat', f'/sys/class/net/{dev}/statistics/{kind}')
                                  .stdout))
            out[dev] = (values[0], values[1])
        return out

    def static_peers(self, name: str) -> str:
        """Return ROS_STATIC_PEERS for host name: every address it can reach on its links."""
        host = self.hosts[name]
        peers = []
        if host.radio_address:
            peers += [h.radio_address for h in self.hosts.values()
                      if h.radio_address and h is not host]
        if name == 'sim':
            peers += [self.hosts[r].wire_addresses['sim'] for r in self.robots]
        elif 'sim' in host.wire_addresses:
            peers.append(self.hosts['sim'].wire_addresses[name])
        return ';'.join(peers)

    def radio_peers(self, name: str) -> str:
        """Return the radio addresses of every other host on the radio, ';'-separated."""
        host = self.hosts[name]
        return ';'.join(h.radio_address for h in self.hosts.values()
                        if h.radio_address and h is not host)

    def wire_peers(self, name: str) -> str:
        """Return what host name reaches on the sim wire: the sim, or (the sim) every robot."""
        if name == 'sim':
            return ';'.join(self.hosts[r].wire_addresses['sim'] for r in self.robots)
        host = self.hosts[name]
        return self.hosts['sim'].wire_addresses[name] if 'sim' in host.wire_addresses else ''

    def environment(self, name: str, base: dict, static_peers: bool = False,
                    radio_only: bool = False, local_domain: Optional[int] = None) -> dict:
        """
        Return base with what a ROS process on host name needs: discovery on its subnets.

        ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET (multicast on the links); with static_peers,
        ROS_STATIC_PEERS lists every address the host can reach (:meth:`static_peers`), or
        with radio_only its teammates' radio addresses only (:meth:`radio_peers`: the team
        domain of radio mode, where the sim wire belongs to each robot's own graph). On
        Cyclone DDS, CYCLONEDDS_URI names the interfaces (:meth:`cyclone_uri`), for
        local_domain too (a radio-mode robot process: its own graph on the wire).
        """
        env = dict(base)
        env.pop('ROS_LOCALHOST_ONLY', None)
        env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'SUBNET'
        env.pop('ROS_STATIC_PEERS', None)
        if static_peers:
            env['ROS_STATIC_PEERS'] = (self.radio_peers(name) if radio_only
                                       else self.static_peers(name))
        if env.get('RMW_IMPLEMENTATION') == 'rmw_cyclonedds_cpp':
            uri = self.cyclone_uri(name, int(env.get('ROS_DOMAIN_ID', '0') or 0),
                                   wire=not radio_only)
            if local_domain is not None:        # a radio-mode robot's own graph
                uri += ',' + self.cyclone_uri(name, local_domain, radio=False)
            env['CYCLONEDDS_URI'] = uri
        return env

    def cyclone_uri(self, name: str, domain: int, radio: bool = True,
                    wire: bool = True) -> str:
        """
        Return a CYCLONEDDS_URI fragment: domain on host name's radio and/or sim wire.

        Cyclone DDS uses one network interface unless told more: on a robot host (radio
        eth0, sim wire eth1) it would announce one address for both, and the sim could not
        reach it (or the teammates, for the other). The host's own processes reach each other
        through these addresses too (Cyclone would take loopback for its only one, and then
        reach nothing else).
        """
        host = self.hosts[name]
        interfaces = [dev for dev in host.links
                      if (dev == 'eth0' and radio) or (dev != 'eth0' and wire)]
        listed = ''.join(f'<NetworkInterface name="{dev}"/>' for dev in interfaces)
        return (f'<CycloneDDS><Domain id="{int(domain)}"><General><Interfaces>{listed}'
                '</Interfaces></General></Domain></CycloneDDS>')

    def local_environment(self, name: str, base: dict, domain: int) -> dict:
        """
        Return base for a robot's own graph in radio mode: domain, this host and its wire.

        What a robot computer's own graph reaches is itself and its sensors: here the sim
        world, over the sim wire (LOCALHOST discovery plus the wire's static peers). The sim
        host gets every robot's wire address, so each robot's graph reaches the sim and the
        sim reaches each robot's, but no robot's graph reaches another's.
        """
        env = dict(base)
        env.pop('ROS_LOCALHOST_ONLY', None)
        env['ROS_DOMAIN_ID'] = str(domain)
        env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
        env['ROS_STATIC_PEERS'] = self.wire_peers(name)
        if env.get('RMW_IMPLEMENTATION') == 'rmw_cyclonedds_cpp':
            env['CYCLONEDDS_URI'] = self.cyclone_uri(name, domain, radio=False)
        return env

    def close(self) -> None:
        """Kill every process in the namespaces and delete them with their links."""
        if self._closed:
            return
        self._closed = True
        for host in self.hosts.values():
            host.kill_all()
        for host in self.hosts.values():
            _delete_netns(host.netns)
        _delete_netns(self.radio_ns)
        atexit.unregister(self.close)
