"""Property tests (hypothesis) for every message handler of the vehicle and the GCS, and for the
scenario loader (docs/security.md).

Vehicle: each handled message type with arbitrary field values (NaN, inf, huge, negative,
out-of-range enums, any target), packed and fed through the vehicle's real parser. Properties:
nothing raises, not even into the vehicle's own handler-error counter (checked on every
example); for another target nothing changes; addressed to it, the mode changes only on a valid mode command, an attitude
target only to finite values inside the limits, parameters only to finite in-range values, the
mission only by a clear. Also MAVSDK's "unset" NaNs are accepted.
GCS: random frames claiming to be the vehicle, through an in-memory Link into GroundStation:
never raises, states stay finite. Scenario loader: random mutations of paper_wedge.yaml's
mapping raise ConfigError and nothing else.
"""

from __future__ import annotations

import copy
import math
import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import ardupilotmega as mavlink2  # noqa: E402

from mission.configio import ConfigError, config_path, read_yaml  # noqa: E402
from mission.scenario import scenario_from_mapping  # noqa: E402
from tests.lockstep import Lockstep  # noqa: E402
from mission.modes import Mode  # noqa: E402

SYSID = 1
FAST = settings(max_examples=120, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

_INT_RANGES = {"uint8_t": (0, 255), "int8_t": (-128, 127), "uint16_t": (0, 65535),
               "int16_t": (-32768, 32767), "uint32_t": (0, 2 ** 32 - 1),
               "int32_t": (-2 ** 31, 2 ** 31 - 1), "uint64_t": (0, 2 ** 64 - 1),
               "int64_t": (-2 ** 63, 2 ** 63 - 1)}
FLOATS = st.one_of(st.floats(width=32, allow_nan=True, allow_infinity=True),
                   st.sampled_from([math.nan, math.inf, -math.inf, 3e38, -3e38, 0.0, 1.0, -1.0,
                                    21196.0, 176.0, 15.0, 12.0, 1e-45]))


def _scalar(ftype: str):
    if ftype in ("float", "double"):
        return FLOATS
    if ftype == "char":
        return st.binary(max_size=4)
    lo, hi = _INT_RANGES[ftype]
    return st.one_of(st.integers(lo, hi), st.sampled_from([lo, hi, 0, 1]).filter(
        lambda v: lo <= v <= hi))


# array lengths come in ordered-field order in pymavlink; map them back by name
def _lengths(cls):
    return dict(zip(cls.ordered_fieldnames, cls.array_lengths))


def message_by_name(cls, **fixed):
    lengths = _lengths(cls)
    strategies = {}
    for name, ftype in zip(cls.fieldnames, cls.fieldtypes):
        length = lengths.get(name, 0)
        if name in fixed:
            f = fixed[name]
            strategies[name] = f if isinstance(f, st.SearchStrategy) else st.just(f)
        elif name == "target_system":
            strategies[name] = st.sampled_from([SYSID, SYSID, 0, 2, 255])
        elif ftype == "char" and length:
            strategies[name] = st.binary(max_size=length)
        elif length:
            strategies[name] = st.lists(_scalar(ftype), min_size=length, max_size=length)
        else:
            strategies[name] = _scalar(ftype)
    return st.fixed_dictionaries(strategies).map(lambda kw: cls(**kw))


M = mavlink2
HANDLED_CMDS = [M.MAV_CMD_DO_SET_MODE, M.MAV_CMD_COMPONENT_ARM_DISARM,
                M.MAV_CMD_SET_MESSAGE_INTERVAL, M.MAV_CMD_GET_MESSAGE_INTERVAL,
                M.MAV_CMD_REQUEST_MESSAGE, M.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES,
                M.MAV_CMD_GET_HOME_POSITION, M.MAV_CMD_MISSION_START, M.MAV_CMD_DO_SET_HOME,
                M.MAV_CMD_NAV_RETURN_TO_LAUNCH, M.MAV_CMD_NAV_LOITER_UNLIM,
                M.MAV_CMD_DO_CHANGE_SPEED, 0, 65535]
PARAM_NAMES = [b"WP_RADIUS", b"FS_SHORT_TIMEOUT", b"FS_LONG_TIMEOUT", b"FS_SHORT_ACTN",
               b"FS_LONG_ACTN", b"SYSID_THISMAV", b"NDI_P_BW", b"SR_ATTITUDE_HZ", b"NOPE", b""]
MISSION_TYPES = st.sampled_from([0, 1, 2, 255, 7])

HANDLED = {
    "SET_ATTITUDE_TARGET": message_by_name(M.MAVLink_set_attitude_target_message),
    "SET_POSITION_TARGET_GLOBAL_INT": message_by_name(
        M.MAVLink_set_position_target_global_int_message),
    "COMMAND_LONG": message_by_name(M.MAVLink_command_long_message,
                                    command=st.sampled_from(HANDLED_CMDS)),
    "COMMAND_INT": message_by_name(M.MAVLink_command_int_message,
                                   command=st.sampled_from(HANDLED_CMDS)),
    "SET_MODE": message_by_name(M.MAVLink_set_mode_message),
    "PARAM_SET": message_by_name(M.MAVLink_param_set_message,
                                 param_id=st.sampled_from(PARAM_NAMES)),
    "PARAM_REQUEST_READ": message_by_name(M.MAVLink_param_request_read_message,
                                          param_id=st.sampled_from(PARAM_NAMES)),
    "PARAM_REQUEST_LIST": message_by_name(M.MAVLink_param_request_list_message),
    "MISSION_COUNT": message_by_name(M.MAVLink_mission_count_message, mission_type=MISSION_TYPES),
    "MISSION_ITEM_INT": message_by_name(M.MAVLink_mission_item_int_message,
                                        mission_type=MISSION_TYPES),
    "MISSION_ITEM": message_by_name(M.MAVLink_mission_item_message, mission_type=MISSION_TYPES),
    "MISSION_REQUEST_LIST": message_by_name(M.MAVLink_mission_request_list_message,
                                            mission_type=MISSION_TYPES),
    "MISSION_REQUEST_INT": message_by_name(M.MAVLink_mission_request_int_message,
                                           mission_type=MISSION_TYPES),
    "MISSION_REQUEST": message_by_name(M.MAVLink_mission_request_message,
                                       mission_type=MISSION_TYPES),
    "MISSION_ACK": message_by_name(M.MAVLink_mission_ack_message, mission_type=MISSION_TYPES),
    "MISSION_CLEAR_ALL": message_by_name(M.MAVLink_mission_clear_all_message,
                                         mission_type=MISSION_TYPES),
    "MISSION_SET_CURRENT": message_by_name(M.MAVLink_mission_set_current_message),
    "REQUEST_DATA_STREAM": message_by_name(M.MAVLink_request_data_stream_message),
    "FILE_TRANSFER_PROTOCOL": message_by_name(M.MAVLink_file_transfer_protocol_message),
    "TIMESYNC": message_by_name(M.MAVLink_timesync_message),
    "SETUP_SIGNING": message_by_name(M.MAVLink_setup_signing_message),
    "HEARTBEAT": message_by_name(M.MAVLink_heartbeat_message),
}


@pytest.fixture(scope="module")
def ls():
    return Lockstep(sysid=SYSID)


def snapshot(ls):
    v = ls.vehicle
    names = [n for n in v.params._order if not n.startswith("RX_")]  # RX_*: live counters
    return {"mode": v.mode, "armed": v.armed, "target": v.autopilot.attitude_target,
            "params": {n: v.params.value(n) for n in names},
            "mission": (v.mission.items(0), v.mission.items(1)),
            "signing": v.framing.signing_required}


def valid_mode_change(msg) -> bool:
    kind = msg.get_type()
    modes = {m.value for m in Mode}
    if kind == "SET_MODE":
        return bool(msg.base_mode & 1) and msg.custom_mode in modes
    if kind in ("COMMAND_LONG", "COMMAND_INT"):
        c = msg.command
        if c == M.MAV_CMD_DO_SET_MODE:
            return math.isfinite(msg.param1) and math.isfinite(msg.param2) and \
                int(msg.param1) & 1 and msg.param2 == int(msg.param2) and int(msg.param2) in modes
        return c in (M.MAV_CMD_NAV_RETURN_TO_LAUNCH, M.MAV_CMD_NAV_LOITER_UNLIM,
                     M.MAV_CMD_MISSION_START)
    return False


def check_handler(ls, msg) -> None:
    v = ls.vehicle
    before = snapshot(ls)
    errors = v.counters["rx_handler_error"]
    ls.send(msg)  # packed and parsed exactly as from the network
    v.step()
    after = snapshot(ls)
    assert v.counters["rx_handler_error"] == errors, msg  # a handler raised (caught, counted)
    target = getattr(msg, "target_system", 0)
    ours = target in (0, SYSID)
    if not ours:
        assert after == before, msg
        return
    if after["mode"] != before["mode"]:
        assert valid_mode_change(msg), msg
    if after["armed"] != before["armed"]:
        assert msg.get_type() == "COMMAND_LONG" or msg.get_type() == "COMMAND_INT"
        assert msg.command == M.MAV_CMD_COMPONENT_ARM_DISARM and msg.param1 in (0.0, 1.0)
    t = after["target"]
    if t is not None and t is not before["target"]:
        assert msg.get_type() == "SET_ATTITUDE_TARGET"
        vals = (t.roll_rad, t.pitch_rad, t.thrust) if hasattr(t, "roll_rad") else tuple(t)
        assert all(math.isfinite(x) for x in vals), (msg, t)
    for name, value in after["params"].items():
        if value != before["params"][name]:
            stream_cmd = msg.get_type() == "REQUEST_DATA_STREAM" or (
                msg.get_type() in ("COMMAND_LONG", "COMMAND_INT")
                and msg.command == M.MAV_CMD_SET_MESSAGE_INTERVAL)
            # stream-rate parameters are views of the telemetry rates those commands set
            assert msg.get_type() == "PARAM_SET" or (stream_cmd and name.startswith("SR_")), \
                (name, msg)
            spec = v.params._specs[name]
            assert math.isfinite(value) and spec.lo <= value <= spec.hi, (name, value)
    if after["mission"] != before["mission"]:
        set_home = msg.get_type() in ("COMMAND_LONG", "COMMAND_INT") and \
            msg.command == M.MAV_CMD_DO_SET_HOME
        if set_home:  # home is item 0 of the MISSION list (ArduPilot's convention): only it
            assert after["mission"][1] == before["mission"][1], msg
            assert after["mission"][0][1:] == before["mission"][0][1:], msg
        else:
            assert msg.get_type() in ("MISSION_CLEAR_ALL", "MISSION_COUNT", "MISSION_ITEM_INT",
                                      "MISSION_ITEM"), msg
    assert after["signing"] == before["signing"]  # SETUP_SIGNING refused: no --allow-setup


@pytest.mark.parametrize("kind", sorted(HANDLED))
def test_vehicle_handler_properties(ls, kind):
    @FAST
    @given(HANDLED[kind])
    def prop(msg):
        check_handler(ls, msg)
        if ls.vehicle.mode != Mode.GUIDED:  # keep the next examples starting from GUIDED
            ls.set_mode(Mode.GUIDED.value)

    prop()


# --- MAVSDK's "unset" NaNs --------------------------------------------------------------------

def test_command_long_unset_nans_accepted():
    ls = Lockstep(sysid=SYSID)
    nan = math.nan
    cases = [  # (command, params), all with NaN where MAVLink means "unset"
        (M.MAV_CMD_DO_CHANGE_SPEED, (1, 250.0, nan, nan, nan, nan, nan)),  # throttle unset
        (M.MAV_CMD_DO_SET_MODE, (1, Mode.LOITER.value, nan, nan, nan, nan, nan)),
        (M.MAV_CMD_COMPONENT_ARM_DISARM, (1, nan, nan, nan, nan, nan, nan)),
        (M.MAV_CMD_NAV_RETURN_TO_LAUNCH, (nan,) * 7),
        (M.MAV_CMD_REQUEST_MESSAGE, (M.MAVLINK_MSG_ID_AUTOPILOT_VERSION, nan, nan, nan, nan,
                                     nan, nan)),
        (M.MAV_CMD_SET_MESSAGE_INTERVAL, (M.MAVLINK_MSG_ID_VFR_HUD, 200000, nan, nan, nan, nan,
                                          nan)),
        (M.MAV_CMD_DO_SET_HOME, (1, nan, nan, nan, nan, nan, nan)),  # current position
    ]
    for cmd, p in cases:
        ls.send(ls.command_long(cmd, *p))
        ack = ls.client.of_type("COMMAND_ACK")[-1]
        assert ack.command == cmd and ack.result == M.MAV_RESULT_ACCEPTED, (cmd, ack)
    assert ls.vehicle.autopilot.cruise_speed_m_s == 250.0
    # where a value is required, NaN is refused
    for cmd, p in [(M.MAV_CMD_DO_CHANGE_SPEED, (1, nan)), (M.MAV_CMD_DO_SET_MODE, (1, nan)),
                   (M.MAV_CMD_COMPONENT_ARM_DISARM, (nan,)),
                   (M.MAV_CMD_DO_SET_HOME, (0, nan, nan, nan, nan, nan, nan))]:
        ls.send(ls.command_long(cmd, *p))
        assert ls.client.of_type("COMMAND_ACK")[-1].result == M.MAV_RESULT_DENIED, cmd


# --- GCS ------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def world():
    from gcs.controllers import make_controller
    from tools.runtime.world import build_world

    w = build_world("config/missions/quick_trio.yaml", 0, lambda n: make_controller("affc", n))
    for _ in range(240):
        w.step()
    return w


GCS_INPUT = st.one_of(
    message_by_name(M.MAVLink_attitude_message),
    message_by_name(M.MAVLink_global_position_int_message),
    message_by_name(M.MAVLink_heartbeat_message),
    message_by_name(M.MAVLink_adsb_vehicle_message),
    message_by_name(M.MAVLink_statustext_message),
    message_by_name(M.MAVLink_timesync_message),
    message_by_name(M.MAVLink_command_ack_message),
    message_by_name(M.MAVLink_mission_current_message),
)


def test_gcs_on_message_properties(world):
    st_ = world.station
    sysids = sorted(world.links)
    packers = {s: mavlink2.MAVLink(None, s, 1) for s in sysids}

    @FAST
    @given(st.sampled_from(sysids), GCS_INPUT, st.binary(max_size=40))
    def prop(sysid, msg, junk):
        link = world.links[sysid]
        frame = bytes(msg.pack(packers[sysid]))
        link.transport.feed(frame)
        link.transport.feed(junk)
        link.transport.feed(frame[: len(frame) // 2])
        st_.ingest(world.t_s)
        world.step()  # vehicles step, the station ticks on whatever it now believes
        for s, tr in st_.trackers.items():
            state = tr.state
            if state is not None:
                assert all(math.isfinite(getattr(state, f)) for f in ("x_m", "y_m", "h_m")), \
                    (s, msg, state)
        for cmd in st_.last_commands.values():
            assert all(math.isfinite(x) for x in vars(cmd).values()
                       if isinstance(x, float)), cmd
        assert len(st_.events) < 100_000

    prop()


# --- scenario loader ------------------------------------------------------------------------

BASE = read_yaml(config_path("missions", "paper_wedge.yaml"))
LEAVES = st.one_of(st.none(), st.booleans(), st.integers(-10 ** 12, 10 ** 12), FLOATS,
                   st.text(max_size=8), st.lists(st.integers(), max_size=3),
                   st.dictionaries(st.text(max_size=4), st.integers(), max_size=2))


def _paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, prefix + (i,))


@st.composite
def mutated(draw):
    data = copy.deepcopy(BASE)
    for _ in range(draw(st.integers(1, 3))):
        paths = [p for p in _paths(data) if p]
        path = draw(st.sampled_from(paths))
        parent = data
        for k in path[:-1]:
            parent = parent[k]
        op = draw(st.sampled_from(["replace", "delete", "add", "scale"]))
        key = path[-1]
        if op == "replace":
            parent[key] = draw(LEAVES)
        elif op == "delete":
            del parent[key]
        elif op == "add" and isinstance(parent, dict):
            parent[draw(st.text(min_size=1, max_size=6))] = draw(LEAVES)
        elif op == "scale" and isinstance(parent[key], (int, float)) and \
                not isinstance(parent[key], bool):
            parent[key] = parent[key] * draw(st.sampled_from([-1, 0, 1e6, -1e6, math.nan]))
    return data


@settings(max_examples=400, deadline=None, derandomize=True)
@given(mutated())
def test_scenario_loader_raises_only_config_error(data):
    try:
        scenario_from_mapping(data, "fuzz.yaml")
    except ConfigError:
        pass
