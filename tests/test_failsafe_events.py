"""One failsafe record (mission/failsafe_event.py): the vehicle keeps it and sends it as a
STATUSTEXT; the ground station decodes the same record, so `formation sim` (the vehicles'
records) and `formation run` (the station's) list the same failsafes."""

import pytest

from gcs.link_policy import LinkSupervisor
from mission.failsafe_event import (MAX_EVENTS, STATUSTEXT_MAX_CHARS, FailsafeEvent,
                                    failsafe_records, from_statustext, to_statustext)
from tools.runtime.impairment import DirectionProfile, LinkProfile, LinkProfiles
from tools.runtime.lockstep import make_world
from tools.runtime.world import fly

QUICK = "config/missions/quick_trio.yaml"
OUTAGE = "outage_10s"  # every link dead from 60 s to 70 s, both directions


@pytest.mark.parametrize("t_s", [0.0, 61.508333, 999.9996, 12345.678, 9_999_999.999])
@pytest.mark.parametrize("trigger, action", [("gcs_link_short", "hold_course"),
                                             ("gcs_link_short", "none"),
                                             ("gcs_link_long", "rtl"),
                                             ("gcs_link_long", "loiter")])
def test_the_statustext_carries_the_whole_record(t_s, trigger, action):
    event = FailsafeEvent(t_s, 3, trigger, action)
    text = to_statustext(event)
    assert text.startswith("Failsafe") and len(text) <= STATUSTEXT_MAX_CHARS
    assert event.t_s == round(t_s, 3)
    assert from_statustext(3, text) == event
    # as a STATUSTEXT's text field arrives: bytes padded with NULs to 50
    assert from_statustext(3, text.encode().ljust(STATUSTEXT_MAX_CHARS, b"\x00")) == event


@pytest.mark.parametrize("text", ["Mode GUIDED", "Reached waypoint #2", "Failsafe",
                                  "Failsafe short at 1.5s: no GCS, hold_course",
                                  "Failsafe short at 1.500s: no GCS, jump"])
def test_other_texts_are_no_failsafe(text):
    assert from_statustext(1, text) is None


def test_a_record_names_a_known_trigger_and_action():
    with pytest.raises(ValueError):
        FailsafeEvent(1.0, 1, "battery", "rtl")
    with pytest.raises(ValueError):
        FailsafeEvent(1.0, 1, "gcs_link_short", "land")


def test_the_station_counts_a_repeated_report_once():
    sup = LinkSupervisor(None, {1: None}, 1, (), lambda t, text: None, lambda sysid: None)
    text = to_statustext(FailsafeEvent(61.5, 1, "gcs_link_short", "hold_course"))
    for _ in range(2):
        sup.on_statustext(1, text)
    sup.on_statustext(1, "Mode GUIDED")
    assert sup.failsafes == [FailsafeEvent(61.5, 1, "gcs_link_short", "hold_course")]


def _vehicle_and_station_records(link_profile, until_s: float):
    world, _ = make_world(QUICK, link_profile=link_profile)
    fly(world, until_s)
    vehicles = failsafe_records(e for v in world.vehicles.values() for e in v.failsafe_events)
    return world, vehicles, failsafe_records(world.station.failsafes)


def test_an_outage_gives_the_same_failsafes_in_the_vehicles_and_at_the_station():
    # the reports sent in the outage are lost; those sent again when the station takes each
    # vehicle back in GUIDED get through
    world, vehicles, station = _vehicle_and_station_records(OUTAGE, 80.0)
    assert vehicles == station
    assert sorted(e["sysid"] for e in vehicles) == sorted(world.vehicles)
    for e in vehicles:  # each vehicle held course in the outage
        assert e["trigger"] == "gcs_link_short" and e["action"] == "hold_course"
        assert 60.0 < e["t_s"] < 70.0


def test_an_uplink_cut_is_reported_at_once_with_the_vehicles_time_to_the_ms():
    # follower 3 hears nothing from 60.37 s to 66.37 s; its reports reach the station at
    # once, and again when it is taken back (counted once)
    cut = LinkProfile(up=DirectionProfile(outages_s=((60.37, 6.0),)))
    world, vehicles, station = _vehicle_and_station_records(LinkProfiles(aircraft={3: cut}), 75.0)
    assert vehicles == station
    (event,) = vehicles
    assert event["sysid"] == 3 and event["trigger"] == "gcs_link_short"
    (escalation,) = world.vehicles[3].failsafe.history
    assert event["t_s"] == round(escalation.t_s, 3) != round(escalation.t_s, 1)
    texts = [text for _, text in world.vehicles[3].events if text.startswith("Failsafe")]
    assert len(texts) == 2  # sent when it fired and when it ended


def test_the_station_keeps_the_latest_reports():
    sup = LinkSupervisor(None, {1: None}, 1, (), lambda t, text: None, lambda sysid: None)
    for k in range(MAX_EVENTS + 5):
        sup.on_statustext(1, to_statustext(FailsafeEvent(float(k), 1, "gcs_link_long", "rtl")))
    assert len(sup.failsafes) == MAX_EVENTS and sup.failsafes[0].t_s == 5.0
