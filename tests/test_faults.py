"""Scheduled sensor faults (vehicle_sim/faults.py): windows of SIM_* parameter changes."""
import pytest

from mission.configio import ConfigError
from mission.scenario import Fault, load_scenario, scenario_from_mapping
from vehicle_sim.cli import spec_from_scenario
from vehicle_sim.faults import FaultSchedule, fault_window
from vehicle_sim.sensors import DEFAULT, SensorSettings


def test_a_window_sets_its_parameters_and_restores_them():
    s = SensorSettings(DEFAULT)
    sched = FaultSchedule(s, (fault_window(Fault(10.0, 2, "gnss_lost", 5.0), 31.2, 3000.0),
                              fault_window(Fault(12.0, 2, "gnss_glitch", 2.0, north_m=50.0),
                                           31.2, 3000.0)))
    assert sched.step(9.99) == [] and s.cfg == DEFAULT
    assert sched.step(10.0) == ["gnss_lost"] and s.cfg.gps1_enable == 0
    assert sched.step(12.0) == ["gnss_glitch 50 m"]
    assert s.cfg.gps1_glitch_lat_deg == pytest.approx(50.0 / 110_900.0, rel=0.01)
    assert sched.step(14.0) == ["gnss_glitch 50 m ended"] and s.cfg.gps1_glitch_lat_deg == 0.0
    assert sched.step(15.0) == ["gnss_lost ended"] and s.cfg == DEFAULT


def _with_faults(faults):
    data = {"name": "f", "aircraft": [
        {"sysid": 1, "role": "leader", "initial": {"x_m": 0, "y_m": 0, "h_m": 3000}},
        {"sysid": 2, "role": "follower", "initial": {"x_m": -500, "y_m": 0, "h_m": 3000}}],
        "formations": {"c": {"slots": {2: {"dx_m": -500, "dy_m": 0}}}},
        "initial_formation": "c", "route": {"waypoints": [{"x_m": 9000, "y_m": 0, "h_m": 3000}]},
        "faults": faults}
    return scenario_from_mapping(data, "f.yaml")


def test_a_scenario_schedules_faults_for_its_aircraft():
    sc = _with_faults([{"t_s": 20, "sysid": 2, "kind": "airspeed_frozen", "duration_s": 5}])
    spec = spec_from_scenario(sc, 2, 0)
    assert [w.changes for w in spec.faults] == [(("arspd_freeze", 1),)]
    assert spec_from_scenario(sc, 1, 0).faults == ()
    with pytest.raises(ConfigError, match="faults"):
        _with_faults([{"t_s": 20, "sysid": 7, "kind": "gnss_lost", "duration_s": 5}])
    with pytest.raises(ConfigError, match="kind"):
        _with_faults([{"t_s": 20, "sysid": 2, "kind": "jamming", "duration_s": 5}])
    assert load_scenario("paper_wedge").faults == ()
