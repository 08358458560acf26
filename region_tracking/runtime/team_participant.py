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
Radio mode's two DDS graphs in one process: the robot's own, and one small team participant.

In radio mode (docs/deployment.md) a robot's own graph (its nodes, their parameter
services, sensors, TF, goal_pose) stays on the robot: the process's default rclpy context
runs on a robot-local domain, discovered on this computer only (ROS_AUTOMATIC_DISCOVERY_RANGE
LOCALHOST, plus the robot's other computers as static peers). What the team needs crosses
the radio through a second rclpy context on the team's domain holding one node
(:func:`make_team_node`) without parameter services, rosout, type description service or
parameter events: the DDS participant of that context announces the rmw's own
ros_discovery_info pair and the team topics, nothing else.

rcl reads the discovery range and static peers from the environment when a context is
initialised, and the DDS reads its own configuration (Cyclone's CYCLONEDDS_URI) when the
context's participant is made, with its first node. :func:`scoped_environment` sets them for
exactly that, and puts the environment back afterwards, even when the block raises: the
process's environment (what child processes inherit) is the one it was started with.
:class:`Network` is one such set of settings, resolved from the process's environment
(:func:`team_network`, :func:`local_network`).

Contract (test/test_team_participant.py): a node of a second context joins the executor of
the default context's nodes (rclpy's and the EventsExecutor) and gets its messages; the two
contexts do not see each other; the team node's graph is its own topics and
ros_discovery_info only. Public rclpy API only (``Context``, ``rclpy.init(context=...,
domain_id=...)``, ``Node.publishers``, ``Node.destroy_publisher``).
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass
import os
from typing import Callable, Iterator, Mapping, Optional, Sequence

import rclpy
from rclpy.context import Context
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions
from region_tracking.runtime import local_endpoints

RANGE_ENV = 'ROS_AUTOMATIC_DISCOVERY_RANGE'
PEERS_ENV = 'ROS_STATIC_PEERS'
DOMAIN_ENV = 'ROS_DOMAIN_ID'
CYCLONE_ENV = 'CYCLONEDDS_URI'
#: Deprecated switch that would override the range (it prints warnings): never set here.
LOCALHOST_ONLY_ENV = 'ROS_LOCALHOST_ONLY'
#: Default robot-local domain of radio mode: above every team id in use here, with ports
#: (7400 + 250 d + ...) above the Linux ephemeral range.
DEFAULT_LOCAL_DOMAIN = 231
#: Cyclone DDS MaxAutoParticipantIndex of the team domain: indices below it are pinged on
#: each static peer (the team link is index 0; Cyclone refuses 0 here).
CYCLONE_TEAM_PARTICIPANTS = 1
#: Cyclone DDS participant announcements of the team participant (see cyclone_fragment): by
#: multicast (one for the team), and by unicast to each static peer.
CYCLONE_SPDP_INTERVAL = '2s'
CYCLONE_SPDP_INTERVAL_UNICAST = '4s'
#: The team domain's one shared topic: every robot writes its reports there, reads the others.
REPORTS_TOPIC = '/team/reports'
#: The Fast DDS data_reader profile that gives the team's reports a multicast locator.
MULTICAST_GROUP = '239.255.0.1'


@dataclass(frozen=True)
class Network:
    """One DDS network a context runs on: domain, discovery range and static peers."""

    domain: int
    discovery_range: str
    static_peers: tuple[str, ...]

    @property
    def multicast(self) -> bool:
        """Say whether data may go by multicast: no static peers, the radio carries it."""
        return self.discovery_range in ('SUBNET', 'SYSTEM_DEFAULT') and not self.static_peers

    def environment(self) -> dict[str, Optional[str]]:
        """Return the environment variables rcl reads for this network (None: unset)."""
        return {DOMAIN_ENV: str(self.domain), RANGE_ENV: self.discovery_range,
                PEERS_ENV: ';'.join(self.static_peers) or None, LOCALHOST_ONLY_ENV: None}


def split_peers(text: str) -> tuple[str, ...]:
    """Return the addresses of a ROS_STATIC_PEERS value (';'-separated, blanks dropped)."""
    return tuple(p.strip() for p in (text or '').split(';') if p.strip())


def check_domain(domain: int) -> int:
    """Return domain if it is a ROS domain id (0..232), else raise ValueError."""
    if not 0 <= int(domain) <= 232:
        raise ValueError(f'a ROS domain id is 0..232, got {domain}')
    return int(domain)


def team_network(domain: int = -1, static_peers: str = '', discovery_range: str = '',
                 environ: Optional[Mapping[str, str]] = None) -> Network:
    """
    Return the team's network: each setting given, or the environment's (-1 / '').

    static_peers 'none' means none even if ROS_STATIC_PEERS is set; an unset range is
    Jazzy's default, SUBNET.
    """
    env = os.environ if environ is None else environ
    if domain < 0:
        domain = int(env.get(DOMAIN_ENV, '') or 0)
    peers = '' if static_peers.strip().lower() == 'none' else (
        static_peers or env.get(PEERS_ENV, ''))
    return Network(check_domain(domain), (discovery_range or env.get(RANGE_ENV, '')
                                          or 'SUBNET').upper(), split_peers(peers))


def local_network(domain: int, static_peers: Sequence[str] = ()) -> Network:
    """Return a robot's own network in radio mode: this computer (and its other ones)."""
    return Network(check_domain(domain), 'LOCALHOST', tuple(static_peers))


@contextlib.contextmanager
def scoped_environment(values: Mapping[str, Optional[str]]) -> Iterator[None]:
    """Set (or, for None, unset) environment variables for the block, then restore them."""
    before = {name: os.environ.get(name) for name in values}
    try:
        for name, value in values.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value
        yield
    finally:
        for name, value in before.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


def cyclone_fragment(network: Network) -> str:
    """
    Return the CYCLONEDDS_URI fragment of a team participant (Cyclone DDS only).

    Participant announcements every CYCLONE_SPDP_INTERVAL (Cyclone's default is most of its
    10 s lease): a robot back in range after its teammates dropped it is found again within
    that, not 8 s later. With static peers the radio is taken to drop multicast: Cyclone
    then sends everything by unicast (it would otherwise send data to a multicast group
    nobody receives), announces to the first two participant ports of each peer (instead
    of rmw_cyclonedds's 33), every CYCLONE_SPDP_INTERVAL_UNICAST (once per peer, each).
    """
    general = discovery = ''
    interval = CYCLONE_SPDP_INTERVAL
    if network.static_peers:
        interval = CYCLONE_SPDP_INTERVAL_UNICAST
        general = '<General><AllowMulticast>false</AllowMulticast></General>'
        discovery = (f'<MaxAutoParticipantIndex>{CYCLONE_TEAM_PARTICIPANTS}'
                     '</MaxAutoParticipantIndex>')
    return (f'<CycloneDDS><Domain id="any">{general}<Discovery><SPDPInterval>'
            f'{interval}</SPDPInterval>{discovery}</Discovery></Domain>'
            '</CycloneDDS>')


def participant_environment(network: Network, rmw: str) -> dict[str, Optional[str]]:
    """Return what to set while a context of network is initialised and its node made."""
    values = network.environment()
    fragment = cyclone_fragment(network) if rmw == 'rmw_cyclonedds_cpp' else ''
    if fragment:
        theirs = os.environ.get(CYCLONE_ENV, '')
        values[CYCLONE_ENV] = fragment + (',' + theirs if theirs else '')   # theirs rules
    return values


def fastdds_reader_profiles(topics: Sequence[str], domain: int,
                            group: str = MULTICAST_GROUP) -> str:
    """
    Return Fast DDS data_reader profiles that give topics a multicast locator.

    rmw_fastrtps gives a DataReader the profile named after its topic: each sample then
    leaves a writer once for every reader in the group, at the domain's RTPS user multicast
    port (7401 + 250 domain). For a radio that carries multicast.
    """
    port = 7400 + 250 * check_domain(domain) + 1
    return ''.join(
        f'    <data_reader profile_name="{topic}">\n'
        '      <multicastLocatorList>\n'
        f'        <locator><udpv4><address>{group}</address><port>{port}</port></udpv4>'
        '</locator>\n'
        '      </multicastLocatorList>\n'
        '    </data_reader>\n' for topic in topics)


#: Set once this process gave Fast DDS the multicast reader profile of the team's reports.
_FASTDDS_MULTICAST_READERS = [False]


def fastdds_profile(ignore_local_endpoints: bool, reader_topics: Sequence[str],
                    domain: int, builtin_multicast: bool = False) -> str:
    """
    Return radio mode's Fast DDS profile file: the process's participants, the team's readers.

    Fast DDS loads one XML file per process, when its first participant is made, and gives
    its default participant profile to every participant of the process:

    - ``fastdds.ignore_local_endpoints`` (runtime/local_endpoints.py), when asked, which also
      keeps the team participant from taking its own reports back;
    - UDP with ``maxInitialPeersRange`` 1 (and shared memory, as Fast DDS's built-in
      transports): a static peer is announced to on its first participant's port only, not
      on four (Fast DDS's default), each of which, closed, also sent back an ICMP error of
      the announcement's size. The team participant is the only one of its domain on a
      robot (so the first); other participants, with the default range, still find this
      process's (and it answers them);
    - two initial announcements instead of five: each goes to every static peer, and the
      periodic ones (every 3 s) follow.

    - with builtin_multicast (a radio that carries multicast), ``avoid_builtin_multicast``
      off: discovery (participant announcements, endpoint discovery and its heartbeats)
      leaves once to the discovery multicast group, not once per teammate (Fast DDS's
      default sends each periodic announcement to every participant it knows by unicast as
      well: a robot's steady discovery grew with the team). Participants on LOCALHOST (the
      robot's own graph) have no multicast discovery locators (rmw_fastrtps), so it does
      not change them.

    reader_topics get a multicast locator (:func:`fastdds_reader_profiles`).
    """
    properties = ('        <propertiesPolicy>\n          <properties>\n'
                  '            <property>\n'
                  '              <name>fastdds.ignore_local_endpoints</name>\n'
                  '              <value>true</value>\n            </property>\n'
                  '          </properties>\n        </propertiesPolicy>\n'
                  if ignore_local_endpoints else '')
    return ('<?xml version="1.0" encoding="UTF-8" ?>\n'
            '<!-- region_tracking radio mode: the robot process and its team participant -->\n'
            '<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">\n'
            '  <profiles>\n'
            '    <transport_descriptors>\n'
            '      <transport_descriptor>\n'
            '        <transport_id>region_tracking_udp</transport_id>\n'
            '        <type>UDPv4</type>\n'
            '        <maxInitialPeersRange>1</maxInitialPeersRange>\n'
            '      </transport_descriptor>\n'
            '      <transport_descriptor>\n'
            '        <transport_id>region_tracking_shm</transport_id>\n'
            '        <type>SHM</type>\n'
            '      </transport_descriptor>\n'
            '    </transport_descriptors>\n'
            '    <participant profile_name="region_tracking_process" '
            'is_default_profile="true">\n'
            '      <rtps>\n'
            '        <userTransports>\n'
            '          <transport_id>region_tracking_udp</transport_id>\n'
            '          <transport_id>region_tracking_shm</transport_id>\n'
            '        </userTransports>\n'
            '        <useBuiltinTransports>false</useBuiltinTransports>\n'
            '        <builtin>\n          <discovery_config>\n'
            '            <initialAnnouncements><count>2</count>'
            '<period><nanosec>100000000</nanosec></period></initialAnnouncements>\n'
            '          </discovery_config>\n'
            + ('          <avoid_builtin_multicast>false</avoid_builtin_multicast>\n'
               if builtin_multicast else '') + '        </builtin>\n'
            + properties + '      </rtps>\n    </participant>\n'
            + fastdds_reader_profiles(reader_topics, domain) + '  </profiles>\n</dds>\n')


def note_fastdds_multicast_readers() -> None:
    """Note that the process's Fast DDS profile gives the team's readers a multicast locator."""
    _FASTDDS_MULTICAST_READERS[0] = True


def data_multicast(rmw: str) -> bool:
    """Return True if the team's data go by multicast on this RMW (where the radio has it)."""
    return rmw == 'rmw_cyclonedds_cpp' or (rmw == 'rmw_fastrtps_cpp'
                                           and _FASTDDS_MULTICAST_READERS[0])


def init_context(network: Network, rmw: str) -> Context:
    """Return a new rclpy context on network (no signal handlers: the process has its own)."""
    context = Context()
    with scoped_environment(participant_environment(network, rmw)):
        rclpy.init(context=context, domain_id=network.domain,
                   signal_handler_options=SignalHandlerOptions.NO)
    return context


def make_team_node(context: Context, network: Network, rmw: str, name: str,
                   namespace: str, node_class: type = Node) -> Node:
    """
    Return the one node of the team participant: no service, no rosout, no parameter events.

    node_class: Node or a subclass taking the same keyword arguments (GuardedNode).
    The participant is made with this node, in the network's environment. rclpy's node
    always creates a /parameter_events publisher; it is destroyed at once, before any peer
    can have been told of it (discovery takes a round trip): nobody sets this node's
    parameters (it has no parameter services), so no event is ever published.
    """
    with scoped_environment(participant_environment(network, rmw)):
        node = node_class(name, namespace=namespace, context=context,
                          start_parameter_services=False, enable_rosout=False,
                          use_global_arguments=False,
                          parameter_overrides=[Parameter('start_type_description_service',
                                                         value=False)])
    for publisher in list(node.publishers):
        if publisher.topic_name == '/parameter_events':
            node.destroy_publisher(publisher)
    return node


def shutdown(context: Optional[Context]) -> None:
    """Shut a team context down once its node is destroyed (twice is harmless)."""
    if context is not None:
        context.try_shutdown()


def namespace_of(ros_args: Sequence[str]) -> str:
    """Return the namespace a ``-r __ns:=...`` of the ROS arguments gives a node ('/' if none)."""
    namespace = '/'
    tokens = list(ros_args)
    for i, token in enumerate(tokens[:-1]):
        if token in ('-r', '--remap') and tokens[i + 1].startswith('__ns:='):
            namespace = tokens[i + 1].split(':=', 1)[1] or '/'
    return namespace if namespace.startswith('/') else '/' + namespace


def add_local_arguments(parser, prefix: str = '') -> None:
    """Add --local-domain and --local-peers (a radio-mode process's own graph) to parser."""
    parser.add_argument('--local-domain', type=int, default=DEFAULT_LOCAL_DOMAIN,
                        help=prefix + "the domain of this robot's own graph (default "
                        f'{DEFAULT_LOCAL_DOMAIN})')
    parser.add_argument('--local-peers', default='',
                        help=prefix + "static peers of this robot's own graph (its other "
                        "computers), ';'-separated")


@contextlib.contextmanager
def first_participants(radio: Optional['RadioProcess'],
                       not_asked: Optional[str]) -> Iterator[None]:
    """
    Make a process's first DDS participants in the block, with its Fast DDS profile.

    Flat mode: runtime/local_endpoints.py's profile (the property), unless not_asked says
    why not. Radio mode: :func:`fastdds_profile`, with the property unless not_asked, on
    Fast DDS without a profile of the user's.
    """
    xml = radio.fastdds_profile_xml(not_asked is None) if radio is not None else None
    if xml is None:
        with local_endpoints.asked(radio is None and not_asked is None):
            yield
        return
    with local_endpoints.asked(True, xml):
        yield
    assert radio is not None
    radio.note_profile()


class TeamParticipant:
    """
    The team context and its one node (:func:`make_team_node`), closed together.

    endpoints, if given, is called with the node as soon as it exists and makes the node's
    endpoints (team_link_node.TeamEndpoints): before teammates have discovered the
    participant, so they learn of all of them at once (each endpoint made afterwards is an
    update of the participant's graph information to every teammate).
    """

    def __init__(self, network: Network, rmw: str, namespace: str,
                 node_class: type = Node,
                 endpoints: Optional[Callable[[Node], object]] = None) -> None:
        self.network = network
        self.rmw = rmw
        self.context = init_context(network, rmw)
        try:
            self.node = make_team_node(self.context, network, rmw, 'team_link', namespace,
                                       node_class)
            self.endpoints = endpoints(self.node) if endpoints is not None else None
        except BaseException:
            shutdown(self.context)
            raise

    def close(self) -> None:
        """Shut the context down (after the executor and the teardown let go of the node)."""
        shutdown(self.context)


class RadioProcess:
    """
    A process in radio mode (``robot --radio``, ``team_link``): its two networks, in order.

    The process's environment describes the team's network (ROS_DOMAIN_ID,
    ROS_AUTOMATIC_DISCOVERY_RANGE, ROS_STATIC_PEERS: as in the flat mode, and as on a base
    station); the process's own context runs on local_domain, LOCALHOST, with local_peers
    (the robot's other computers), and so does any child process (:meth:`child_environment`).
    The team participant is made first (:meth:`open_team`): a process numbers its
    participants in the order they are made, and the team's must be the first, whose ports
    its teammates' static-peer announcements reach (:func:`fastdds_profile`).
    """

    def __init__(self, local_domain: int, local_peers: str = '',
                 environ: Optional[Mapping[str, str]] = None) -> None:
        env = os.environ if environ is None else environ
        self.team = team_network(environ=env)
        self.local = local_network(local_domain, split_peers(local_peers))
        if self.team.domain == self.local.domain:
            raise ValueError(f"the robot's own domain ({self.local.domain}) is the team's "
                             "ROS_DOMAIN_ID: radio mode needs a domain of the robot's own")
        self.rmw = (env.get('RMW_IMPLEMENTATION', '') or '').strip() or 'rmw_fastrtps_cpp'

    def fastdds_profile_xml(self, ignore_local_endpoints: bool) -> Optional[str]:
        """Return the process's Fast DDS profile, or None (another RMW, a profile of yours)."""
        if self.rmw != 'rmw_fastrtps_cpp' or any(
                os.environ.get(name, '').strip() for name in (local_endpoints.PROFILES_ENV,
                                                              local_endpoints.PROFILES_ENV_3)):
            return None
        return fastdds_profile(ignore_local_endpoints,
                               [REPORTS_TOPIC] if self.team.multicast else [],
                               self.team.domain, builtin_multicast=self.team.multicast)

    def note_profile(self) -> None:
        """Note that the process's Fast DDS profile is this one (its multicast readers)."""
        if self.team.multicast:
            note_fastdds_multicast_readers()

    @contextlib.contextmanager
    def local_environment(self) -> Iterator[None]:
        """Within the block, rcl initialises contexts on the robot's own network."""
        with scoped_environment(self.local.environment()):
            yield

    def open_team(self, namespace: str, node_class: type = Node,
                  endpoints: Optional[Callable[[Node], object]] = None) -> TeamParticipant:
        """Make the team participant: before the process's first node of its own graph."""
        return TeamParticipant(self.team, self.rmw, namespace, node_class, endpoints)

    def child_environment(self) -> dict:
        """Return the environment of a child process on the robot's own graph."""
        env = dict(os.environ)
        for name, value in self.local.environment().items():
            if value is None:
                env.pop(name, None)
            else:
                env[name] = value
        return env
