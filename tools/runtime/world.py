"""`formation sim`: the same vehicles and GCS code in one process, in lockstep, on a virtual clock.

Every vehicle is a :class:`vehicle_sim.vehicle.Vehicle`; the GCS is a
:class:`gcs.station.GroundStation`; between them run in-memory links that carry *encoded*
MAVLink 2 bytes through the same parsers as UDP. The mission is uploaded to the leader and
downloaded back by the GCS with the real mission protocol. Time advances one plant step
(1/120 s) at a time for all aircraft, then the GCS ticks; nothing reads the wall clock except
the progress display and the wall-time accounting (``World.vehicles_wall_s``, ``gcs_wall_s``:
where the run's time went, never fed back), so a seed gives the same flight bit for bit.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from gcs.build import build_station
from gcs.link import Link
from gcs.runfolder import ExitStatus
from gcs.station import GroundStation
from mission.encoding import encode_scenario
from mission.items import MISSION_TYPE_FENCE, MISSION_TYPE_MISSION
from mission.protocol import PATIENT_RETRIES, MissionClient
from mission.scenario import Scenario, as_scenario
from tools.runtime.impairment import LinkImpairment, LinkProfile, LinkProfiles
from vehicle_sim.cli import spec_from_scenario
from vehicle_sim.config import load_settings
from vehicle_sim.vehicle import Vehicle


@dataclass
class World:
    """Vehicles, links and the GCS of one lockstep run.

    ``impairments`` (sysid -> :class:`tools.runtime.impairment.LinkImpairment`) sit on the links of
    the aircraft a link profile names: frames are submitted at simulation time and delivered
    when due, every step, in a fixed order (repeatable for a seed).
    """

    scenario: Scenario
    vehicles: dict[int, Vehicle]
    links: dict[int, Link]
    station: GroundStation | None = None
    impairments: dict[int, LinkImpairment] = field(default_factory=dict)
    steps: int = 0
    wall_start_s: float = field(default_factory=time.perf_counter)
    vehicles_wall_s: float = 0.0  # wall time spent stepping the vehicles (s)
    gcs_wall_s: float = 0.0       # ... and in the GCS's ticks (s)

    @property
    def t_s(self) -> float:
        return self.vehicles[self.scenario.leader().sysid].t_s

    def step(self) -> None:
        # impaired links deliver what falls due at the same points of the step as a clean link
        # does (and at once what is due when sent, see _carry): the GCS's frames before the
        # vehicles step, the vehicles' frames before the GCS ticks; so a profile with no
        # delay flies exactly as clean links
        if self.impairments:
            t = self.t_s
            for sysid, imp in self.impairments.items():
                v = self.vehicles[sysid]
                for frame in imp.up.due(t):
                    v.receive(frame, "gcs")
        w0 = time.perf_counter()
        for v in self.vehicles.values():
            v.step()
        self.steps += 1
        if self.impairments:
            t = self.t_s
            for sysid, imp in self.impairments.items():
                link = self.links[sysid]
                for frame in imp.down.due(t):
                    link.transport.feed(frame)
        w1 = time.perf_counter()
        self.vehicles_wall_s += w1 - w0
        if self.station is not None:
            self.station.tick(self.t_s)
            self.gcs_wall_s += time.perf_counter() - w1

    def truth(self) -> dict[int, tuple[float, float, float, float]]:
        """sysid -> (x_m north, y_m east, h_m up, chi_rad track) of every plant's true state,
        in the scenario's local frame (the recorder's truth source)."""
        origin = self.scenario.origin
        out = {}
        for sysid, v in self.vehicles.items():
            s = v.plant.state
            x, y, h = origin.to_local(s.lat_deg, s.lon_deg, s.alt_m)
            out[sysid] = (x, y, h, s.course_rad + origin.north_offset_rad(s.lat_deg, s.lon_deg))
        return out

    def client(self, sysid: int) -> MissionClient:
        """A mission client on the GCS side of ``sysid``'s link, advancing the world to wait."""
        link = self.links[sysid]
        inbox: list = []

        def recv(timeout_s: float):
            end = self.t_s + timeout_s
            while True:
                if not inbox:
                    inbox.extend(link.poll(self.t_s))
                while inbox:
                    m = inbox.pop(0)
                    if m.get_type().startswith("MISSION"):
                        return m
                if self.t_s >= end:
                    return None
                self.step()

        return MissionClient(link.send, recv, lambda: self.t_s, target_system=sysid,
                             own_sysid=255, retries=PATIENT_RETRIES)


def _carry(direction, frame: bytes, t_s: float, deliver: Callable[[bytes], None]) -> None:
    """Hand ``frame`` to an impaired direction at ``t_s`` and deliver at once what is due now
    (with no delay, as a clean link does); later frames are delivered by :meth:`World.step`."""
    direction.submit(frame, t_s)
    for f in direction.due(t_s):
        deliver(f)


def build_world(scenario: Scenario | str | Path, seed: int = 0, controller=None,
                gcs_config=None, recorder=None, avoider="off",
                link_profiles: LinkProfiles | None = None, settings=None, tap=None) -> World:
    """The world of ``scenario`` (a :class:`~mission.scenario.Scenario`, or a file or name
    under config/missions/, parsed once), its mission uploaded to the leader and downloaded
    by the GCS, whose station :func:`gcs.build.build_station` builds.

    ``controller``: a controller name, or a factory (number of followers -> controller);
    default the scenario's. ``avoider``: an avoidance mode name or object (default ``off``).
    ``tap``: the station's tap (:data:`gcs.build.Tap`). ``settings``: the vehicles'
    VehicleSettings (default: the project's config/)."""
    scenario = as_scenario(scenario)
    settings = settings or load_settings()
    vehicles: dict[int, Vehicle] = {}
    links: dict[int, Link] = {}
    impairments: dict[int, LinkImpairment] = {}
    holder: dict = {}
    for ac in scenario.aircraft:
        spec = spec_from_scenario(scenario, ac.sysid, seed)
        sysid = ac.sysid
        prof = link_profiles.for_sysid(sysid) if link_profiles is not None else None
        if prof is None or prof == LinkProfile():
            link = Link.in_memory(sysid, lambda frame, s=sysid: holder[s].receive(frame, "gcs"))
            v = Vehicle(spec, settings, link.transport.feed)
        else:
            imp = impairments[sysid] = LinkImpairment(prof, seed, stream=sysid)
            link = Link.in_memory(sysid, lambda frame, i=imp, s=sysid: _carry(
                i.up, frame, holder[s].t_s, lambda f, s=s: holder[s].receive(f, "gcs")))
            v = Vehicle(spec, settings, lambda frame, i=imp, lk=link, s=sysid: _carry(
                i.down, frame, holder[s].t_s, lk.transport.feed))
        holder[sysid] = v
        v.start()
        vehicles[sysid], links[sysid] = v, link
    world = World(scenario, vehicles, links, impairments=impairments)
    leader = scenario.leader().sysid
    ms = encode_scenario(scenario)
    client = world.client(leader)
    client.upload(ms.mission, MISSION_TYPE_MISSION)
    if ms.fence:
        client.upload(ms.fence, MISSION_TYPE_FENCE)
    mission = client.download(MISSION_TYPE_MISSION)
    fence = client.download(MISSION_TYPE_FENCE)
    controller = controller or scenario.guidance.controller
    if callable(controller):
        controller = controller(len(scenario.followers()))
    world.station = build_station(scenario, controller, avoider, gcs_config, links=links,
                                  mission=mission, fence=fence, recorder=recorder, tap=tap)
    world.station.request_streams(world.t_s)
    return world


def target_reached(world: World) -> bool:
    """The GCS's estimate of the leader has reached the route's target."""
    sc = world.scenario
    st = world.station.trackers[sc.leader().sysid].state
    return st is not None and sc.route.reached(st.x_m, st.y_m)


def fly(world: World, until_s: float | None = None,
        progress: Callable[[World], None] | None = None, *, wall_budget_s: float | None = None,
        wall_clock: Callable[[], float] = time.perf_counter) -> ExitStatus:
    """Step until the scenario's end condition; returns how the flight ended.

    ``progress(world)`` is called once per simulated second. ``wall_budget_s``: a batch run's
    budget of wall time (``wall_clock`` seconds, checked once per simulated second): past it
    the flight ends with :attr:`ExitStatus.TIMEOUT`.
    """
    limit = until_s if until_s is not None else world.scenario.route.time_limit_s
    every = int(round(1.0 / world.vehicles[world.scenario.leader().sysid].plant.dt_s))
    deadline = None if wall_budget_s is None else wall_clock() + wall_budget_s
    while True:
        world.step()
        if world.steps % every == 0:
            if progress is not None:
                progress(world)
            if target_reached(world):
                return ExitStatus.TARGET_REACHED
            if deadline is not None and wall_clock() > deadline:
                return ExitStatus.TIMEOUT
        if world.t_s >= limit:
            return ExitStatus.TIME_LIMIT
