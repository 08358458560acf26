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
A small Foxglove WebSocket client and message decoder for the tests.

Speaks the server side of foxglove-sdk (subprotocol ``foxglove.sdk.v1``, the Foxglove
WebSocket protocol): reads ``serverInfo`` and ``advertise``, subscribes, and decodes
binary ``messageData`` frames with the schema each channel advertised (protobuf channels
through google.protobuf from the advertised FileDescriptorSet, JSON channels as JSON).
"""

from __future__ import annotations

import base64
import functools
import json
import struct
import time
from typing import Callable, Iterable, Optional

from google.protobuf import descriptor_pb2, descriptor_pool, json_format, message_factory
from websockets.sync.client import connect

SUBPROTOCOL = 'foxglove.sdk.v1'
MESSAGE_DATA = 0x01


@functools.lru_cache(maxsize=None)
def _message_class(schema_name: str, schema: bytes):
    files = descriptor_pb2.FileDescriptorSet.FromString(schema)
    pool = descriptor_pool.DescriptorPool()
    for proto in files.file:
        pool.Add(proto)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(schema_name))


def decode_protobuf(schema_name: str, schema: bytes, payload: bytes) -> dict:
    """Return a protobuf payload as a dict (field names as in the .proto, defaults filled)."""
    message = _message_class(schema_name, bytes(schema)).FromString(payload)
    return json_format.MessageToDict(message, preserving_proto_field_name=True,
                                     always_print_fields_with_no_presence=True)


def decode_sdk_message(message) -> dict:
    """Return a foxglove.messages object (anything with encode/get_schema) as a dict."""
    schema = message.get_schema()
    return decode_protobuf(schema.name, bytes(schema.data), message.encode())


def decode(channel: dict, payload: bytes):
    """Decode one payload of an advertised channel (dict from the ``advertise`` op)."""
    if channel['encoding'] == 'json':
        return json.loads(payload)
    if channel['encoding'] == 'protobuf':
        return decode_protobuf(channel['schemaName'], base64.b64decode(channel['schema']),
                               payload)
    raise ValueError(f"cannot decode encoding {channel['encoding']!r}")


class LiveClient:
    """A blocking client of a Foxglove WebSocket server."""

    def __init__(self, url: str, timeout: float = 10.0) -> None:
        self.ws = connect(url, subprotocols=[SUBPROTOCOL], open_timeout=timeout,
                          max_size=None).__enter__()
        self.server_info: Optional[dict] = None
        self.channels: dict[int, dict] = {}      # channel id -> advertised channel
        self.subscriptions: dict[int, int] = {}  # subscription id -> channel id
        self.messages: dict[str, list] = {}      # topic -> decoded messages
        self._next_id = 1

    def close(self) -> None:
        """Close the connection."""
        self.ws.close()

    def _handle(self, frame) -> None:
        if isinstance(frame, str):
            op = json.loads(frame)
            if op.get('op') == 'serverInfo':
                self.server_info = op
            elif op.get('op') == 'advertise':
                for channel in op['channels']:
                    self.channels[channel['id']] = channel
            elif op.get('op') == 'unadvertise':
                for cid in op['channelIds']:
                    self.channels.pop(cid, None)
            return
        if frame and frame[0] == MESSAGE_DATA:
            sub_id, = struct.unpack_from('<I', frame, 1)
            channel = self.channels.get(self.subscriptions.get(sub_id, -1))
            if channel is not None:
                self.messages.setdefault(channel['topic'], []).append(
                    decode(channel, frame[13:]))

    def pump(self, seconds: float) -> None:
        """Receive and handle frames for about `seconds`."""
        end = time.monotonic() + seconds
        while True:
            left = end - time.monotonic()
            if left <= 0:
                return
            try:
                self._handle(self.ws.recv(timeout=left))
            except TimeoutError:
                return

    def topics(self) -> dict[str, dict]:
        """Return {topic: advertised channel}."""
        return {c['topic']: c for c in self.channels.values()}

    def subscribe(self, topics: Iterable[str]) -> None:
        """Subscribe to the advertised channels of these topics (not yet subscribed)."""
        done = set(self.subscriptions.values())
        subs = []
        for cid, channel in self.channels.items():
            if channel['topic'] in set(topics) and cid not in done:
                subs.append({'id': self._next_id, 'channelId': cid})
                self.subscriptions[self._next_id] = cid
                self._next_id += 1
        if subs:
            self.ws.send(json.dumps({'op': 'subscribe', 'subscriptions': subs}))

    def wait_for(self, condition: Callable[['LiveClient'], bool], timeout: float,
                 subscribe: Callable[['LiveClient'], Iterable[str]] = lambda c: ()) -> bool:
        """Pump until condition(self) holds (subscribing to subscribe(self) as channels come)."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            self.subscribe(subscribe(self))
            if condition(self):
                return True
            self.pump(0.2)
        return condition(self)
