"""The vehicle on its sensors (vehicle_sim/navigation.py): the truth with ideal sensors, the
estimate otherwise; SIM_* parameters live over MAVLink; GPS_RAW_INT, EKF_STATUS_REPORT and the
navigation STATUSTEXTs as ArduPlane sends them. Real MAVLink bytes, lockstep, no wall clock."""

import dataclasses
import math

import numpy as np
import pytest

from mission.configio import config_path
from mission.scenario import load_scenario, sensors_of, with_sensors
from mission.sensorsel import sensors_choice
from tests.lockstep import Lockstep, mavlink2
from vehicle_sim.sensors import DEFAULT, IDEAL, PRESETS, load_sensors
from vehicle_sim.vehicle import VehicleSpec

GPS_RAW_INT = mavlink2.MAVLINK_MSG_ID_GPS_RAW_INT
EKF_STATUS = mavlink2.MAVLINK_MSG_ID_EKF_STATUS_REPORT


def _stream(ls: Lockstep, msg_id: int, hz: float) -> None:
    ls.send(ls.command_long(mavlink2.MAV_CMD_SET_MESSAGE_INTERVAL, msg_id, 1e6 / hz))


def _param_set(ls: Lockstep, name: str, value: float) -> None:
    ls.send(mavlink2.MAVLink_param_set_message(1, 1, name.encode(), value,
                                               mavlink2.MAV_PARAM_TYPE_REAL32))


def test_the_presets_are_the_ones_the_scenarios_name():
    assert set(PRESETS) == {"ideal", "default"}
    assert load_sensors("ideal") is IDEAL
    assert load_sensors("default") == DEFAULT  # config/sensors.yaml: the default preset
    assert sensors_choice("ideal") == "ideal"
    with pytest.raises(ValueError, match="neither a sensor preset"):
        sensors_choice("no_such_receiver")


def test_scenarios_choose_sensors_and_the_command_line_overrides():
    paper = load_scenario("paper_wedge")
    assert paper.sensors == "ideal" and sensors_of(paper, 2) == "ideal"
    user = load_scenario("low_slow")
    assert user.sensors is None and sensors_of(user, 2) == "default"
    assert sensors_of(with_sensors(paper, "default"), 3) == "default"
    f = config_path("sensors.yaml")
    assert sensors_of(with_sensors(user, str(f)), 2) == str(f)


def test_ideal_sensors_fly_the_truth_itself():
    ls = Lockstep(VehicleSpec(sysid=1, sensors=IDEAL))
    ls.run(1.0)
    v = ls.vehicle
    assert v.nav.ideal and v.nav.state is v.plant.state and v.nav.estimate is None


def test_a_sim_parameter_set_in_flight_switches_to_the_sensors_at_once():
    ls = Lockstep(VehicleSpec(sysid=1, sensors=IDEAL))
    _stream(ls, GPS_RAW_INT, 10.0)
    ls.run(1.0)
    assert all(m.h_acc == 0 for m in ls.client.of_type("GPS_RAW_INT"))
    _param_set(ls, "SIM_GPS1_WHT_H", 3.0)
    ls.run(0.05)
    ack = [m for m in ls.client.of_type("PARAM_VALUE") if m.param_id == "SIM_GPS1_WHT_H"]
    assert ack and ack[-1].param_value == pytest.approx(3.0)
    assert not ls.vehicle.nav.ideal
    n = len(ls.client.of_type("GPS_RAW_INT"))
    ls.run(1.0)
    fresh = ls.client.of_type("GPS_RAW_INT")[n:]
    assert fresh and all(m.h_acc > 0 for m in fresh)  # the receiver model's accuracy
    assert ls.vehicle.nav.estimate is not None and ls.vehicle.nav.state is not ls.vehicle.plant.state


def test_gps_raw_int_scatters_about_a_straight_track_by_the_configured_noise():
    white = 2.0  # m per horizontal axis, nothing else
    p = dataclasses.replace(IDEAL, gps1_hz=5, gps1_white_h_m=white)
    ls = Lockstep(VehicleSpec(sysid=1, sensors=p, seed=3))
    _stream(ls, GPS_RAW_INT, 5.0)
    ls.run(60.0)
    fixes = ls.client.of_type("GPS_RAW_INT")[5:]
    t = np.array([m.time_usec * 1e-6 for m in fixes])
    lat = np.array([m.lat * 1e-7 for m in fixes])
    lon = np.array([m.lon * 1e-7 for m in fixes])
    north = (lat - lat[0]) * math.radians(1.0) * 6.3568e6
    east = (lon - lon[0]) * math.radians(1.0) * 6.3781e6 * math.cos(math.radians(lat[0]))
    for axis in (north, east):
        resid = axis - np.polyval(np.polyfit(t, axis, 2), t)  # about the smooth track
        assert resid.std() == pytest.approx(white, rel=0.2)


def test_gnss_lost_is_reported_and_the_estimate_dead_reckons():
    ls = Lockstep(VehicleSpec(sysid=1, sensors=DEFAULT, seed=1))
    _stream(ls, EKF_STATUS, 5.0)
    _stream(ls, GPS_RAW_INT, 5.0)
    ls.run(10.0)
    assert ls.client.of_type("EKF_STATUS_REPORT")[-1].flags & mavlink2.EKF_POS_HORIZ_ABS
    _param_set(ls, "SIM_GPS1_ENABLE", 0)
    ls.run(8.0)
    last = ls.client.of_type("EKF_STATUS_REPORT")[-1]
    assert not last.flags & mavlink2.EKF_POS_HORIZ_ABS  # no fix for longer than the timeout
    assert last.flags & mavlink2.EKF_PRED_POS_HORIZ_ABS  # still dead-reckoning
    assert ls.client.of_type("GPS_RAW_INT")[-1].fix_type < 3
    texts = [m.text for m in ls.client.of_type("STATUSTEXT")]
    assert "GPS 1: lost fix" in texts
    est, truth = ls.vehicle.nav.estimate, ls.vehicle.plant.state
    assert abs(est.lat_deg - truth.lat_deg) * 111e3 < 50.0  # 8 s of dead reckoning
    _param_set(ls, "SIM_GPS1_ENABLE", 1)
    ls.run(3.0)
    assert "GPS 1: 3D fix" in [m.text for m in ls.client.of_type("STATUSTEXT")]
    assert ls.client.of_type("EKF_STATUS_REPORT")[-1].flags & mavlink2.EKF_POS_HORIZ_ABS


def test_a_glitch_is_announced():
    ls = Lockstep(VehicleSpec(sysid=1, sensors=DEFAULT, seed=2))
    ls.run(10.0)
    _param_set(ls, "SIM_GPS1_GLTCH_X", 50.0 / 111e3)  # 50 m north
    ls.run(1.0)
    assert "GPS Glitch" in [m.text for m in ls.client.of_type("STATUSTEXT")]
