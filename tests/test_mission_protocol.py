"""Mission protocol client and server over an in-memory lossy link, on a virtual clock.

The link encodes every message to MAVLink 2 bytes and parses it on the other side (real
headers, float32 rounding), drops each datagram with a seeded Bernoulli draw per direction, and
pumps the server (handle + tick) whenever the client waits, advancing virtual time. No wall clock.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pymavlink.dialects.v20 import ardupilotmega as mavlink2

from mission.items import (CMD_FORMATION_CHANGE, CMD_FORMATION_SLOT, MISSION_TYPE_FENCE,
                           MISSION_TYPE_MISSION, MISSION_TYPE_RALLY, MissionItem)
from mission.protocol import (DEFAULT_RETRIES, GLOBAL_FRAMES, SUPPORTED_FRAMES, MissionClient,
                              MissionProtocolError, MissionServer, legacy_item_msg)
from mission.protocol_server import Z_REQUIRED_COMMANDS

VEHICLE = 1
GCS = 255
R = mavlink2


class VirtualClock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


class Endpoint:
    """Encodes outgoing messages as one side of the link would on the wire."""

    def __init__(self, sysid: int, compid: int) -> None:
        self.mav = R.MAVLink(None, srcSystem=sysid, srcComponent=compid)
        self.parser = R.MAVLink(None)

    def encode(self, msg) -> bytes:
        buf = msg.pack(self.mav)
        self.mav.seq = (self.mav.seq + 1) % 256
        return bytes(buf)

    def decode(self, buf: bytes):
        return self.parser.parse_buffer(buf)[0]


class MemoryLink:
    """Client <-> server link with independent, seeded loss per direction."""

    def __init__(self, *, loss_up: float = 0.0, loss_down: float = 0.0, seed: int = 0,
                 step_s: float = 0.005, server_kwargs: dict | None = None) -> None:
        self.clock = VirtualClock()
        self.rng_up = np.random.default_rng([seed, 1])
        self.rng_down = np.random.default_rng([seed, 2])
        self.loss_up, self.loss_down = loss_up, loss_down
        self.step_s = step_s
        self.gcs = Endpoint(GCS, 190)
        self.vehicle = Endpoint(VEHICLE, 1)
        self.to_server: deque[bytes] = deque()
        self.to_client: deque[bytes] = deque()
        self.sent_by_server: list = []
        self.changes: list[int] = []
        self.dead = False
        self.server = MissionServer(self._server_send, self.clock, own_sysid=VEHICLE,
                                    on_change=self.changes.append, **(server_kwargs or {}))

    def _server_send(self, msg) -> None:
        self.sent_by_server.append(msg)
        if not self.dead and self.rng_down.random() >= self.loss_down:
            self.to_client.append(self.vehicle.encode(msg))

    def client_send(self, msg) -> None:
        if not self.dead and self.rng_up.random() >= self.loss_up:
            self.to_server.append(self.gcs.encode(msg))

    def inject(self, msg, *, src: Endpoint | None = None) -> bool:
        """Deliver one message straight to the server (encoded by ``src``, default the GCS)."""
        return self.server.handle(self.gcs.decode((src or self.gcs).encode(msg)))

    def pump(self) -> None:
        while self.to_server:
            self.server.handle(self.vehicle.decode(self.to_server.popleft()))
        self.server.tick()

    def recv(self, timeout_s: float):
        deadline = self.clock.t + timeout_s
        while True:
            self.pump()
            if self.to_client:
                return self.gcs.decode(self.to_client.popleft())
            if self.clock.t >= deadline:
                return None
            self.clock.t = min(deadline, self.clock.t + self.step_s)

    def client(self, **kwargs) -> MissionClient:
        return MissionClient(self.client_send, self.recv, self.clock, target_system=VEHICLE,
                             own_sysid=GCS, **kwargs)

    def acks(self) -> list[tuple[int, int]]:
        return [(m.type, m.mission_type) for m in self.sent_by_server
                if m.get_type() == "MISSION_ACK"]


def waypoints(n: int, alt_m: float = 3000.0, lat0: float = 31.2) -> list[MissionItem]:
    """A route of ``n`` items: waypoints, with a formation slot and change sprinkled in."""
    items = []
    for i in range(n):
        if i % 10 == 5:
            items.append(MissionItem(seq=i, frame=R.MAV_FRAME_MISSION, command=CMD_FORMATION_SLOT,
                                     param1=1, param2=2 + i % 4, param3=-500.0, param4=250.5,
                                     z=-10.0))
        elif i % 10 == 7:
            items.append(MissionItem(seq=i, frame=R.MAV_FRAME_MISSION,
                                     command=CMD_FORMATION_CHANGE, param1=2))
        else:
            items.append(MissionItem(seq=i, frame=R.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
                                     command=R.MAV_CMD_NAV_WAYPOINT, param4=math.nan,
                                     x=int(round((lat0 + 0.001 * i) * 1e7)), y=1215000000 + 37 * i,
                                     z=alt_m + 0.5 * i))
    return items


def fence(n: int = 2) -> list[MissionItem]:
    return [MissionItem(seq=i, frame=R.MAV_FRAME_GLOBAL_INT,
                        command=R.MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION, param1=200.0, param2=0,
                        param3=30.0, x=315000000 + 10000 * i, y=1215025000 - 9000 * i,
                        z=4000.0 + 500 * i, mission_type=MISSION_TYPE_FENCE) for i in range(n)]


def assert_same(got, want) -> None:
    assert len(got) == len(want)
    for a, b in zip(got, want):
        assert a.same_content(b), (a, b)


# --- missions through lossy links and a silent connection ------------------------------------

@pytest.mark.parametrize("seed", [0, 1, 2])
def test_200_items_through_20_percent_loss_both_ways(seed):
    link = MemoryLink(loss_up=0.2, loss_down=0.2, seed=seed)
    client = link.client()
    items = waypoints(200)
    seen = []
    client.upload(items, progress=lambda done, total: seen.append((done, total)))
    assert_same(link.server.items(MISSION_TYPE_MISSION), items)
    assert seen[-1] == (200, 200)
    assert link.changes == [MISSION_TYPE_MISSION]
    got = client.download()
    assert_same(got, items)
    assert link.clock.t < 120.0  # virtual seconds; retries did happen but stayed bounded


def test_dead_link_raises_after_retries_with_clear_message():
    link = MemoryLink()
    link.dead = True
    client = link.client()
    with pytest.raises(MissionProtocolError) as exc:
        client.upload(waypoints(3))
    msg = str(exc.value)
    assert "upload to system 1" in msg and "item 0" in msg
    assert f"after {DEFAULT_RETRIES} retries" in msg and "1.5 s timeout" in msg
    assert link.clock.t == pytest.approx(1.5 * (DEFAULT_RETRIES + 1), abs=0.02)  # 9 s
    with pytest.raises(MissionProtocolError, match="download from system 1: no MISSION_COUNT"):
        client.download()


def test_link_dying_mid_upload_names_the_item_and_keeps_the_old_mission():
    link = MemoryLink()
    client = link.client()
    old = waypoints(4)
    client.upload(old)
    calls = []

    def die_at_10(done, total):
        calls.append(done)
        if done == 10:
            link.dead = True

    with pytest.raises(MissionProtocolError, match=r"no MISSION_REQUEST for item 11 after 5 "
                       r"retries \(1.5 s timeout, re-sent every 0.25 s\)"):
        client.upload(waypoints(50), progress=die_at_10)
    assert link.clock.t == pytest.approx(9.0, abs=0.02)  # dead since item 10 was requested
    assert link.server.upload_in_progress or link.server.rejected["upload_timeout"] == 1
    link.clock.t += 1.0  # the server gives up on its own (9 s without item 11)
    link.server.tick()
    assert not link.server.upload_in_progress
    assert link.server.rejected["upload_timeout"] == 1
    assert_same(link.server.items(), old)


def _bad_item_case(kind: str):
    """(message for seq 1 of a 3-item upload, expected MISSION_ACK code)."""
    good = waypoints(3)[1]
    if kind == "unknown_frame":
        return replace(good, frame=42).to_msg(VEHICLE, 1), \
            R.MAV_MISSION_UNSUPPORTED_FRAME
    if kind == "local_frame":
        return replace(good, frame=R.MAV_FRAME_LOCAL_NED).to_msg(VEHICLE, 1), \
            R.MAV_MISSION_UNSUPPORTED_FRAME
    if kind == "nan_latitude":
        return R.MAVLink_mission_item_message(VEHICLE, 1, 1, R.MAV_FRAME_GLOBAL_RELATIVE_ALT, 16,
                                              0, 1, 0, 0, 0, math.nan, math.nan, 121.5, 3000.0), \
            R.MAV_MISSION_INVALID_PARAM5_X
    if kind == "inf_longitude":
        return R.MAVLink_mission_item_message(VEHICLE, 1, 1, R.MAV_FRAME_GLOBAL_RELATIVE_ALT, 16,
                                              0, 1, 0, 0, 0, math.nan, 31.2, math.inf, 3000.0), \
            R.MAV_MISSION_INVALID_PARAM6_Y
    if kind == "latitude_out_of_range":
        return R.MAVLink_mission_item_int_message(VEHICLE, 1, 1, R.MAV_FRAME_GLOBAL_INT, 16, 0, 1,
                                                  0, 0, 0, 0, 910000000, 0, 100.0), \
            R.MAV_MISSION_INVALID_PARAM5_X
    if kind == "nan_altitude":
        return R.MAVLink_mission_item_int_message(VEHICLE, 1, 1, R.MAV_FRAME_GLOBAL_INT, 16, 0, 1,
                                                  0, 0, 0, 0, 312000000, 1215000000, math.nan), \
            R.MAV_MISSION_INVALID_PARAM7
    if kind == "out_of_order":
        return waypoints(3)[2].to_msg(VEHICLE, 1), R.MAV_MISSION_INVALID_SEQUENCE
    if kind == "fence_command_in_mission":
        return replace(fence(1)[0], seq=1, mission_type=0).to_msg(VEHICLE, 1), \
            R.MAV_MISSION_UNSUPPORTED
    raise AssertionError(kind)


@pytest.mark.parametrize("kind", ["unknown_frame", "local_frame", "nan_latitude", "inf_longitude",
                                  "latitude_out_of_range", "nan_altitude", "out_of_order",
                                  "fence_command_in_mission"])
def test_bad_item_gets_matching_ack_and_old_mission_stays(kind):
    link = MemoryLink()
    old = waypoints(5)
    link.client().upload(old)
    bad, code = _bad_item_case(kind)
    link.inject(R.MAVLink_mission_count_message(VEHICLE, 1, 3, 0))
    link.inject(waypoints(3)[0].to_msg(VEHICLE, 1))
    link.sent_by_server.clear()
    assert link.inject(bad)
    assert link.acks() == [(code, MISSION_TYPE_MISSION)]
    assert not link.server.upload_in_progress
    assert_same(link.server.items(), old)
    assert link.changes == [MISSION_TYPE_MISSION]  # only the first upload


def test_client_reports_the_nack_by_name():
    link = MemoryLink(server_kwargs={
        "validate_item": lambda it: R.MAV_MISSION_INVALID_PARAM3 if it.seq == 2 else None})
    with pytest.raises(MissionProtocolError, match="refused item 2: MAV_MISSION_INVALID_PARAM3") \
            as exc:
        link.client().upload(waypoints(4))
    assert exc.value.result == R.MAV_MISSION_INVALID_PARAM3 and exc.value.seq == 2
    assert link.server.items() == ()


def test_nan_where_mavlink_means_unset_is_accepted():
    link = MemoryLink()
    items = [MissionItem(seq=0, frame=R.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, command=16,
                         param1=math.nan, param2=math.nan, param3=math.nan, param4=math.nan,
                         x=312000000, y=1215000000, z=3000.0),
             MissionItem(seq=1, frame=R.MAV_FRAME_MISSION, command=R.MAV_CMD_DO_CHANGE_SPEED,
                         param1=0, param2=200.0, param3=math.nan, param4=math.nan, z=math.nan)]
    link.client().upload(items)
    assert_same(link.client().download(), items)


def test_cancelled_upload_leaves_the_old_mission():
    link = MemoryLink()
    old = waypoints(5)
    link.client().upload(old)
    link.inject(R.MAVLink_mission_count_message(VEHICLE, 1, 3, 0))
    link.inject(waypoints(3)[0].to_msg(VEHICLE, 1))
    assert link.server.upload_in_progress
    link.inject(R.MAVLink_mission_ack_message(VEHICLE, 1, R.MAV_MISSION_OPERATION_CANCELLED, 0))
    assert not link.server.upload_in_progress
    n_sent = len(link.sent_by_server)
    link.inject(waypoints(3)[1].to_msg(VEHICLE, 1))  # late item: ignored
    link.clock.t += 5.0
    link.server.tick()
    assert len(link.sent_by_server) == n_sent
    assert_same(link.server.items(), old)


def test_count_above_max_items_is_no_space_and_keeps_mission():
    link = MemoryLink(server_kwargs={"max_items": 50})
    old = waypoints(50)
    client = link.client()
    client.upload(old)
    with pytest.raises(MissionProtocolError, match="MAV_MISSION_NO_SPACE") as exc:
        client.upload(waypoints(51))
    assert exc.value.result == R.MAV_MISSION_NO_SPACE
    assert "MISSION_COUNT (51 items)" in str(exc.value)
    assert_same(link.server.items(), old)


def test_fence_round_trip_is_independent_of_the_mission():
    link = MemoryLink(loss_up=0.1, loss_down=0.1, seed=7)
    client = link.client()
    route, zones = waypoints(12), fence(3)
    client.upload(route)
    client.upload(zones, mission_type=MISSION_TYPE_FENCE)
    assert_same(client.download(MISSION_TYPE_FENCE), zones)
    assert_same(client.download(), route)
    client.clear(MISSION_TYPE_FENCE)
    assert client.download(MISSION_TYPE_FENCE) == ()
    assert_same(link.server.items(MISSION_TYPE_MISSION), route)
    assert link.changes == [MISSION_TYPE_MISSION, MISSION_TYPE_FENCE, MISSION_TYPE_FENCE]


def test_fence_rejects_non_fence_commands_and_rally_is_unsupported():
    link = MemoryLink()
    client = link.client()
    wrong = [replace(waypoints(1)[0], mission_type=MISSION_TYPE_FENCE)]
    with pytest.raises(MissionProtocolError, match=r"upload \(FENCE\) to system 1.*UNSUPPORTED"):
        client.upload(wrong, mission_type=MISSION_TYPE_FENCE)
    with pytest.raises(MissionProtocolError, match="MAV_MISSION_UNSUPPORTED"):
        client.upload(waypoints(2), mission_type=MISSION_TYPE_RALLY)
    with pytest.raises(MissionProtocolError, match=r"download \(RALLY\).*MAV_MISSION_UNSUPPORTED"):
        client.download(MISSION_TYPE_RALLY)


def test_clear_and_count_zero_empty_the_list():
    link = MemoryLink()
    client = link.client()
    client.upload(waypoints(6))
    client.clear()
    assert link.server.items() == ()
    client.upload(waypoints(6))
    client.upload([])
    assert link.server.items() == ()
    assert client.download() == ()


def test_set_current_and_item_reached():
    link = MemoryLink()
    client = link.client()
    client.upload(waypoints(8))
    client.set_current(5)
    assert link.server.current_seq == 5
    cur = [m for m in link.sent_by_server if m.get_type() == "MISSION_CURRENT"][-1]
    assert (cur.seq, cur.total) == (5, 8)
    got = client.download()
    assert [it.current for it in got] == [0, 0, 0, 0, 0, 1, 0, 0]
    with pytest.raises(MissionProtocolError, match="no MISSION_CURRENT with seq 99"):
        client.set_current(99)
    assert link.server.current_seq == 5
    assert link.server.rejected["set_current_out_of_range"] == DEFAULT_RETRIES + 1
    link.server.item_reached(6)
    assert link.sent_by_server[-1].get_type() == "MISSION_ITEM_REACHED"
    assert link.sent_by_server[-1].seq == 6


def test_messages_for_another_target_are_ignored():
    link = MemoryLink()
    old = waypoints(3)
    link.client().upload(old)
    n_sent = len(link.sent_by_server)
    assert not link.inject(R.MAVLink_mission_clear_all_message(2, 1, 0))
    assert not link.inject(R.MAVLink_mission_count_message(7, 1, 0, 0))
    assert not link.inject(R.MAVLink_mission_set_current_message(3, 1, 1))
    assert link.server.rejected["other_target_system"] == 3
    assert len(link.sent_by_server) == n_sent
    assert_same(link.server.items(), old)
    # broadcast target_system 0 is for us
    assert link.inject(R.MAVLink_mission_request_list_message(0, 0, 0))
    assert link.sent_by_server[-1].get_type() == "MISSION_COUNT"


def test_duplicate_items_lost_ack_and_legacy_messages_are_tolerated():
    link = MemoryLink()
    items = waypoints(3)
    link.inject(R.MAVLink_mission_count_message(VEHICLE, 1, 3, 0))
    link.inject(items[0].to_msg(VEHICLE, 1))
    link.inject(items[0].to_msg(VEHICLE, 1))  # resend
    assert link.sent_by_server[-1].get_type() == "MISSION_REQUEST"  # as ArduPilot asks
    assert link.sent_by_server[-1].seq == 1
    link.inject(legacy_item_msg(items[1], VEHICLE, 1))  # legacy MISSION_ITEM is fine too
    link.inject(items[2].to_msg(VEHICLE, 1))
    assert link.acks()[-1] == (R.MAV_MISSION_ACCEPTED, 0)
    link.inject(items[2].to_msg(VEHICLE, 1))  # the client did not see our ACK: repeat it
    assert link.acks()[-2:] == [(R.MAV_MISSION_ACCEPTED, 0)] * 2
    stored = link.server.items()
    assert_same([stored[0], stored[2]], [items[0], items[2]])
    # legacy float32 degrees: ~1e-5 deg resolution at lon 121.5
    assert abs(stored[1].x - items[1].x) <= 100 and abs(stored[1].y - items[1].y) <= 100
    # legacy download: MISSION_REQUEST -> MISSION_ITEM (float degrees)
    link.inject(R.MAVLink_mission_request_message(VEHICLE, 1, 0, 0))
    legacy = link.sent_by_server[-1]
    assert legacy.get_type() == "MISSION_ITEM"
    assert legacy.x == pytest.approx(items[0].lat_deg)


def test_second_uploader_is_denied_while_one_is_in_progress():
    link = MemoryLink()
    other = Endpoint(254, 190)
    link.inject(R.MAVLink_mission_count_message(VEHICLE, 1, 3, 0))
    link.sent_by_server.clear()
    link.inject(R.MAVLink_mission_count_message(VEHICLE, 1, 2, 0), src=other)
    ack = link.sent_by_server[-1]
    assert ack.get_type() == "MISSION_ACK" and ack.type == R.MAV_MISSION_DENIED
    assert ack.target_system == 254
    assert link.server.upload_in_progress


def test_server_gives_up_after_its_retries():
    link = MemoryLink()
    link.inject(R.MAVLink_mission_count_message(VEHICLE, 1, 3, 0))
    for _ in range(64 * 10):  # 10 s in exact binary steps
        link.clock.t += 1 / 64
        link.server.tick()
    requests = [m for m in link.sent_by_server if m.get_type() == "MISSION_REQUEST"]
    # re-requested every 0.25 s until 5 retries of 1.5 s (9 s) have passed
    assert len(requests) == 36
    assert {m.seq for m in requests} == {0}
    assert link.acks() == [(R.MAV_MISSION_OPERATION_CANCELLED, 0)]
    assert not link.server.upload_in_progress


# --- property: random message sequences ------------------------------------------------------

_frames = st.sampled_from(sorted(SUPPORTED_FRAMES) + [1, 4, 42, 200])
_floats = st.one_of(st.floats(width=32), st.sampled_from([0.0, 1.0, 3000.0]))
_commands = st.sampled_from([16, 17, 112, 178, 5004, 5003, 5100, 31010, 31011, 9999])
_mtypes = st.sampled_from([0, 0, 1, 1, 2, 255])
_targets = st.sampled_from([VEHICLE, VEHICLE, VEHICLE, 0, 2])
_seqs = st.integers(0, 6)

_messages = st.one_of(
    st.builds(lambda t, c, m: R.MAVLink_mission_count_message(t, 1, c, m),
              _targets, st.integers(0, 6), _mtypes),
    st.builds(lambda t, s, f, c, p, x, y, z, m: R.MAVLink_mission_item_int_message(
        t, 1, s, f, c, 0, 1, p, p, p, p, x, y, z, m),
        _targets, _seqs, _frames, _commands, _floats,
        st.integers(-2**31, 2**31 - 1), st.integers(-2**31, 2**31 - 1), _floats, _mtypes),
    st.builds(lambda t, s, f, c, p, x, y, z, m: R.MAVLink_mission_item_message(
        t, 1, s, f, c, 0, 1, p, p, p, p, x, y, z, m),
        _targets, _seqs, _frames, _commands, _floats, _floats, _floats, _floats, _mtypes),
    st.builds(lambda t, m: R.MAVLink_mission_request_list_message(t, 1, m), _targets, _mtypes),
    st.builds(lambda t, s, m: R.MAVLink_mission_request_int_message(t, 1, s, m),
              _targets, _seqs, _mtypes),
    st.builds(lambda t, s, m: R.MAVLink_mission_request_message(t, 1, s, m),
              _targets, _seqs, _mtypes),
    st.builds(lambda t, a, m: R.MAVLink_mission_ack_message(t, 1, a, m),
              _targets, st.sampled_from([0, 1, 15]), _mtypes),
    st.builds(lambda t, m: R.MAVLink_mission_clear_all_message(t, 1, m), _targets, _mtypes),
    st.builds(lambda t, s: R.MAVLink_mission_set_current_message(t, 1, s), _targets, _seqs),
    st.builds(lambda dt: ("wait", dt), st.floats(0.0, 2.0)),
)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(_messages, max_size=40))
def test_random_message_sequences_never_break_the_server(sequence):
    link = MemoryLink()
    server = link.server
    for step in sequence:
        before = {t: server.items(t) for t in (0, 1)}
        n_sent = len(link.sent_by_server)
        if isinstance(step, tuple):
            link.clock.t += step[1]
            server.tick()
        else:
            assert isinstance(link.inject(step), bool)
        new = link.sent_by_server[n_sent:]
        for t in (0, 1):
            after = server.items(t)
            if after != before[t]:
                # the stored list only changes together with an ACCEPTED ack for that type
                assert any(m.get_type() == "MISSION_ACK" and m.type == 0
                           and m.mission_type in (t, 255) for m in new)
            assert [it.seq for it in after] == list(range(len(after)))
            for it in after:
                assert it.frame in SUPPORTED_FRAMES and it.mission_type == t
                if it.frame in GLOBAL_FRAMES:
                    assert abs(it.x) <= 900000000 and abs(it.y) <= 1800000000
        for m in new:  # everything the server says must encode
            link.vehicle.encode(m)
        assert 0 <= server.current_seq <= max(len(server.items(0)) - 1, 0)


_corruptions = st.sampled_from(["none", "none", "frame", "nan_lat", "seq_skip", "nan_alt"])


@st.composite
def _uploads(draw):
    n = draw(st.integers(1, 8))
    mission_type = draw(st.sampled_from([MISSION_TYPE_MISSION, MISSION_TYPE_FENCE]))
    corrupt = draw(_corruptions)
    at = draw(st.integers(0, n - 1))
    dup = draw(st.booleans())
    return ("upload", n, mission_type, corrupt, at, dup)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.one_of(_uploads(), _messages.filter(
    lambda m: isinstance(m, tuple) or m.get_type() != "MISSION_CLEAR_ALL")), max_size=25))
def test_stored_lists_change_only_on_complete_valid_uploads(sequence):
    link = MemoryLink()
    server = link.server
    other = Endpoint(254, 190)  # noise comes from another GCS
    for step in sequence:
        if isinstance(step, tuple) and step[0] == "wait":
            link.clock.t += step[1]
            server.tick()
            continue
        if not isinstance(step, tuple):
            before = {t: server.items(t) for t in (0, 1)}
            n_sent = len(link.sent_by_server)
            link.inject(step, src=other)
            accepted = any(m.get_type() == "MISSION_ACK" and m.type == 0
                           for m in link.sent_by_server[n_sent:])
            assert accepted or all(server.items(t) == before[t] for t in (0, 1))
            continue
        _, n, mission_type, corrupt, at, dup = step
        items = waypoints(n) if mission_type == MISSION_TYPE_MISSION else fence(n)
        before = {t: server.items(t) for t in (0, 1)}
        n_sent = len(link.sent_by_server)
        link.inject(R.MAVLink_mission_count_message(VEHICLE, 1, n, mission_type))
        for i, it in enumerate(items):
            msg = it.to_msg(VEHICLE, 1)
            if i == at and corrupt == "frame":
                msg.frame = 42
            elif i == at and corrupt == "nan_lat":
                msg = R.MAVLink_mission_item_message(VEHICLE, 1, i, R.MAV_FRAME_GLOBAL, 16, 0, 1,
                                                     0, 0, 0, 0, math.nan, 121.5, 100.0,
                                                     mission_type)
            elif i == at and corrupt == "nan_alt":
                if it.command in Z_REQUIRED_COMMANDS:
                    msg.z = math.nan
                else:  # NaN z means "unset" there (e.g. a formation change): not a corruption
                    corrupt = "none"
            elif i == at and corrupt == "seq_skip":
                msg.seq = i + 1
            link.inject(msg)
            if dup:
                link.inject(msg)
        acks = [m for m in link.sent_by_server[n_sent:]
                if m.get_type() == "MISSION_ACK" and m.target_system == GCS]
        if acks and acks[0].type == R.MAV_MISSION_ACCEPTED:
            assert corrupt == "none"
            assert_same(server.items(mission_type), items)
        else:
            assert all(server.items(t) == before[t] for t in (0, 1))
            if corrupt == "none":  # only refused because the other GCS was mid-upload
                assert acks and acks[0].type == R.MAV_MISSION_DENIED
        assert server.items(1 - mission_type) == before[1 - mission_type]


# --- home at seq 0, MISSION_REQUEST (docs/vehicle.md, "Missions") ---------------------------

HOME = MissionItem(seq=0, frame=R.MAV_FRAME_GLOBAL_INT, command=R.MAV_CMD_NAV_WAYPOINT,
                   x=312000000, y=1215000000, z=12.0)


def test_with_a_home_provider_an_empty_mission_lists_home_at_seq_0():
    link = MemoryLink(server_kwargs={"home_item": lambda: HOME})
    client = link.client()
    assert_same(client.download(), [HOME])  # at boot
    client.upload(waypoints(3))
    assert_same(client.download(), waypoints(3))  # an upload is kept as sent
    client.upload([])
    assert_same(client.download(), [HOME])  # a 0-item upload
    client.upload(waypoints(2))
    client.clear()
    assert_same(client.download(), [HOME])  # a clear
    assert client.download(MISSION_TYPE_FENCE) == ()  # fences have no home
    link.inject(R.MAVLink_mission_set_current_message(VEHICLE, 1, 0))
    assert link.server.current_seq == 0


def test_uploads_are_requested_with_mission_request_and_answered_exactly():
    """The server asks with MISSION_REQUEST (ArduPilot's); our client answers MISSION_ITEM_INT,
    so degE7 positions are stored exactly, not through float32 degrees."""
    link = MemoryLink()
    items = waypoints(4)
    link.client().upload(items)
    kinds = {m.get_type() for m in link.sent_by_server} - {"MISSION_ACK"}
    assert kinds == {"MISSION_REQUEST"}
    stored = link.server.items()
    assert [(it.x, it.y) for it in stored] == [(it.x, it.y) for it in items]
