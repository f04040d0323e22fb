"""The scenario model: one YAML file describes one formation flight (docs/missions.md, "Schema"; docs/model.md).

Loaded with :mod:`mission.configio` into frozen dataclasses, so every field is type- and
range-checked and unknown keys are rejected. Cross-field rules (one leader, unique sysids, a slot
for every follower in every formation, a valid schedule of formation changes...) live in
``__post_init__`` and raise :class:`ScenarioValueError`, which :func:`load_scenario` turns into a
:class:`~mission.configio.ConfigError` naming the file, the full key path and the expectation,
e.g. ``config/missions/x.yaml: formations.wedge.slots.4: expected a slot for follower 4``.

Frames: local x north, y east, h up (metres) about :attr:`Scenario.origin`; formation offsets
(dx forward along the leader's reference course, dy right, dh up) are in the formation's frame
(docs/avoidance.md, "The formation's frame").
The schema with units, defaults and ranges is documented in ``docs/missions.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Literal

from mission.adsb_emitter import DEFAULT_EMITTER, EMITTER_TYPES
from mission.configio import ConfigError, config_path, from_mapping, read_yaml, rng
from mission.geodesy import GeoOrigin
from mission.sensorsel import DEFAULT_SENSORS, sensors_choice

_POS_M = rng(-2_000_000.0, 2_000_000.0)  # local horizontal positions: within 2000 km
_ALT_M = rng(-1_000.0, 25_000.0)  # local heights relative to the origin altitude
_OFFSET_M = rng(-50_000.0, 50_000.0)  # formation slot offsets
_SPEED_M_S = rng(50.0, 600.0)  # F-15 flight envelope, true airspeed


class ScenarioValueError(ValueError):
    """A cross-field check failed; ``key_path`` is relative to the dataclass that raised it."""

    def __init__(self, key_path: str, expected: str):
        self.key_path = key_path
        self.expected = expected
        super().__init__(f"{key_path}: expected {expected}" if key_path else f"expected {expected}")


def _check_sensors(value: str | None, key: str) -> None:
    if value is not None:
        try:
            sensors_choice(value)
        except ValueError as exc:
            raise ScenarioValueError(key, str(exc)) from None


def _join(base: str, sub: str) -> str:
    if base in ("", "<root>"):
        return sub
    if not sub:
        return base
    return f"{base}{sub}" if sub.startswith("[") else f"{base}.{sub}"


# the JSBSim aircraft an aircraft flies unless its ``model`` names another (docs/vehicle.md,
# "Aircraft types")
DEFAULT_MODEL = "f15"


@dataclass(frozen=True)
class FlightCondition:
    """Altitude above sea level (m) and true airspeed (m/s)."""

    alt_m: float
    speed_m_s: float


@dataclass(frozen=True)
class Origin(GeoOrigin):
    """Geodetic origin of the local frame: degrees, metres (WGS-84). Is a :class:`GeoOrigin`."""

    lat_deg: float = field(default=31.2, metadata=rng(-89.0, 89.0))
    lon_deg: float = field(default=121.5, metadata=rng(-180.0, 180.0))
    alt_m: float = field(default=0.0, metadata=rng(-500.0, 9_000.0))

    def geo(self) -> GeoOrigin:
        """A plain :class:`GeoOrigin` with the same values."""
        return GeoOrigin(self.lat_deg, self.lon_deg, self.alt_m)


@dataclass(frozen=True)
class InitialState:
    """Initial state of an aircraft: local position (m), true airspeed (m/s), heading (deg)."""

    x_m: float = field(metadata=_POS_M)
    y_m: float = field(metadata=_POS_M)
    h_m: float = field(metadata=rng(100.0, 25_000.0))
    speed_m_s: float = field(default=200.0, metadata=_SPEED_M_S)
    heading_deg: float = field(default=0.0, metadata=rng(-180.0, 360.0))
    mode: Literal["GUIDED", "AUTO", "LOITER", "CRUISE"] = "GUIDED"


@dataclass(frozen=True)
class AircraftSpec:
    """One simulated aircraft. ``sysid`` 1..250 (255 is the GCS); ``name`` defaults to ``uav<sysid>``."""

    sysid: int = field(metadata=rng(1, 250))
    role: Literal["leader", "follower"]
    initial: InitialState
    name: str = ""
    # its sensor models (mission.sensorsel), overriding the scenario's ``sensors``
    sensors: str | None = None
    # its JSBSim aircraft, a key of config/aircraft/types.yaml (the vehicle checks that its
    # onboard model can read it: docs/vehicle.md, "Aircraft types")
    model: str = DEFAULT_MODEL

    def __post_init__(self):
        if not self.name:
            object.__setattr__(self, "name", f"uav{self.sysid}")
        elif not self.name.strip():
            raise ScenarioValueError("name", "a non-blank name")
        _check_sensors(self.sensors, "sensors")


@dataclass(frozen=True)
class Slot:
    """A follower's offset from the leader in the formation's frame (m; on the leader's
    reference course): forward, right, up."""

    dx_m: float = field(metadata=_OFFSET_M)
    dy_m: float = field(metadata=_OFFSET_M)
    dh_m: float = field(default=0.0, metadata=rng(-5_000.0, 5_000.0))


@dataclass(frozen=True)
class Formation:
    """A named formation: one :class:`Slot` per follower sysid.

    In YAML the name is the key under ``formations``; a ``name`` key, if given, must equal it.
    """

    slots: dict[int, Slot]
    name: str = ""


@dataclass(frozen=True)
class FormationChange:
    """At ``t_s`` (s of simulation time after the start) switch to formation ``formation``."""

    t_s: float = field(metadata=rng(0.0, 86_400.0, lo_open=True))
    formation: str


FAULT_KINDS = ("gnss_glitch", "gnss_lost", "airspeed_frozen", "baro_glitch")


@dataclass(frozen=True)
class Fault:
    """A sensor fault on aircraft ``sysid`` from ``t_s`` for ``duration_s`` (s of simulation
    time), set as ArduPilot SITL sets one, by its SIM_* parameters (docs/vehicle.md,
    "Faults"): ``gnss_glitch`` moves the fixes by (``north_m``, ``east_m``, ``up_m``);
    ``gnss_lost`` takes the fix away; ``airspeed_frozen`` holds the airspeed reading;
    ``baro_glitch`` moves the baro altitude by ``up_m``."""

    t_s: float = field(metadata=rng(0.0, 86_400.0))
    sysid: int = field(metadata=rng(1, 250))
    kind: Literal["gnss_glitch", "gnss_lost", "airspeed_frozen", "baro_glitch"]
    duration_s: float = field(metadata=rng(0.0, 86_400.0, lo_open=True))
    north_m: float = field(default=0.0, metadata=rng(-100_000.0, 100_000.0))
    east_m: float = field(default=0.0, metadata=rng(-100_000.0, 100_000.0))
    up_m: float = field(default=0.0, metadata=rng(-10_000.0, 10_000.0))


@dataclass(frozen=True)
class Waypoint:
    """A route waypoint in local coordinates (m) with its acceptance radius (m)."""

    x_m: float = field(metadata=_POS_M)
    y_m: float = field(metadata=_POS_M)
    h_m: float = field(metadata=rng(100.0, 25_000.0))
    acceptance_radius_m: float = field(default=500.0, metadata=rng(0.0, 50_000.0, lo_open=True))


@dataclass(frozen=True)
class Route:
    """The leader's route and the end condition of a run.

    The run ends when the leader is within ``target_radius_m`` of the last waypoint (horizontal
    distance), or at ``time_limit_s``. ``speed_m_s`` is the leader's commanded true airspeed.
    """

    waypoints: tuple[Waypoint, ...]
    speed_m_s: float = field(default=200.0, metadata=_SPEED_M_S)
    target_radius_m: float = field(default=1_000.0, metadata=rng(0.0, 50_000.0, lo_open=True))
    time_limit_s: float = field(default=600.0, metadata=rng(0.0, 86_400.0, lo_open=True))

    def __post_init__(self):
        if not self.waypoints:
            raise ScenarioValueError("waypoints", "at least one waypoint")

    @property
    def target(self) -> Waypoint:
        """The last waypoint (the run's target)."""
        return self.waypoints[-1]

    def reached(self, x_m: float, y_m: float) -> bool:
        """Whether a leader at (``x_m`` north, ``y_m`` east) has reached the target: within
        ``target_radius_m`` of it, horizontally."""
        tgt = self.target
        return (x_m - tgt.x_m) ** 2 + (y_m - tgt.y_m) ** 2 <= self.target_radius_m ** 2


@dataclass(frozen=True)
class StaticObstacle:
    """A vertical cylinder from the ground to ``height_m`` (local h, m) about axis (x_m, y_m).

    Distance is measured to the threat surface (radius ``threat_radius_m``); aircraft must keep
    ``safe_distance_m`` from it.
    """

    x_m: float = field(metadata=_POS_M)
    y_m: float = field(metadata=_POS_M)
    height_m: float = field(metadata=rng(0.0, 30_000.0, lo_open=True))
    threat_radius_m: float = field(metadata=rng(0.0, 50_000.0, lo_open=True))
    safe_distance_m: float = field(default=30.0, metadata=rng(0.0, 10_000.0))


@dataclass(frozen=True)
class MovingObstacle:
    """A cylinder (ground to ``height_m``) starting at (x_m, y_m) moving at (vx, vy) m/s north/east.

    It is seen by the aircraft as ADS-B traffic reporting altitude ``h_m`` (local h, m;
    ``None`` means its top, ``height_m``). Radii and distances in metres.

    A pop-up threat (docs/avoidance.md, "Pop-up threats"): its transponder is silent before
    ``appears_at_s`` (s of simulation time), and an aircraft hears it only within
    ``detect_range_m`` (m, horizontal; None: the world's ``adsb_range_m``). It moves and counts
    for the safety metrics all along: only what the GCS can know of it changes.
    ``adsb_emitter``: the emitter category its ADSB_VEHICLE reports (:mod:`mission.adsb_emitter`;
    the GCS assumes a threat radius per category, config/gcs.yaml ``adsb_emitter_radius_m``).
    """

    x_m: float = field(metadata=_POS_M)
    y_m: float = field(metadata=_POS_M)
    vx_m_s: float = field(metadata=rng(-1_000.0, 1_000.0))
    vy_m_s: float = field(metadata=rng(-1_000.0, 1_000.0))
    radius_m: float = field(metadata=rng(0.0, 50_000.0, lo_open=True))
    height_m: float = field(metadata=rng(0.0, 30_000.0, lo_open=True))
    safe_distance_m: float = field(default=30.0, metadata=rng(0.0, 10_000.0))
    h_m: float | None = field(default=None, metadata=rng(-1_000.0, 30_000.0))
    appears_at_s: float = field(default=0.0, metadata=rng(0.0, 86_400.0))
    detect_range_m: float | None = field(default=None, metadata=rng(0.0, 500_000.0, lo_open=True))
    adsb_emitter: str = DEFAULT_EMITTER

    def __post_init__(self):
        if self.adsb_emitter not in EMITTER_TYPES:
            raise ScenarioValueError("adsb_emitter", "an ADS-B emitter category, one of "
                                     + ", ".join(EMITTER_TYPES))

    @property
    def report_h_m(self) -> float:
        """Altitude (local h, m) its ADS-B transponder reports."""
        return self.height_m if self.h_m is None else self.h_m

    def position_at(self, t_s: float) -> tuple[float, float]:
        """Axis position (x_m, y_m) at simulation time ``t_s`` (s)."""
        return self.x_m + self.vx_m_s * t_s, self.y_m + self.vy_m_s * t_s


@dataclass(frozen=True)
class World:
    """Wind (m/s, NED components the air moves towards), turbulence level, ADS-B range (m)."""

    wind_north_m_s: float = field(default=0.0, metadata=rng(-60.0, 60.0))
    wind_east_m_s: float = field(default=0.0, metadata=rng(-60.0, 60.0))
    wind_down_m_s: float = field(default=0.0, metadata=rng(-20.0, 20.0))
    turbulence: Literal["none", "light", "moderate", "severe"] = "none"
    adsb_range_m: float = field(default=20_000.0, metadata=rng(0.0, 500_000.0, lo_open=True))


@dataclass(frozen=True)
class GuidanceSelection:
    """Which follower controller the GCS runs and which APF mode (docs/model.md)."""

    controller: Literal["pid", "fc", "affc", "affc_t2"] = "affc"
    apf_mode: Literal["predictive", "lookahead", "paper"] = "predictive"


@dataclass(frozen=True)
class Scenario:
    """One formation flight. See the module docstring and ``docs/missions.md``."""

    name: str
    aircraft: tuple[AircraftSpec, ...]
    formations: dict[str, Formation]
    initial_formation: str
    route: Route
    origin: Origin = field(default_factory=Origin)
    formation_changes: tuple[FormationChange, ...] = ()
    faults: tuple[Fault, ...] = ()
    static_obstacles: tuple[StaticObstacle, ...] = ()
    moving_obstacles: tuple[MovingObstacle, ...] = ()
    world: World = field(default_factory=World)
    guidance: GuidanceSelection = field(default_factory=GuidanceSelection)
    links: str | None = None
    min_separation_m: float = field(default=100.0, metadata=rng(0.0, 10_000.0, lo_open=True))
    # every aircraft's sensor models (mission.sensorsel); None: config/sensors.yaml's
    sensors: str | None = None

    def __post_init__(self):
        _check_sensors(self.sensors, "sensors")
        if not self.name.strip():
            raise ScenarioValueError("name", "a non-blank scenario name")
        if isinstance(self.origin, GeoOrigin) and not isinstance(self.origin, Origin):
            object.__setattr__(self, "origin", Origin(self.origin.lat_deg, self.origin.lon_deg,
                                                      self.origin.alt_m))
        self._check_aircraft()
        self._check_formations()
        self._check_schedule()
        self._check_faults()

    def _check_aircraft(self) -> None:
        if not self.aircraft:
            raise ScenarioValueError("aircraft", "at least one aircraft (the leader)")
        seen: dict[int, int] = {}
        for i, ac in enumerate(self.aircraft):
            if ac.sysid in seen:
                raise ScenarioValueError(f"aircraft[{i}].sysid",
                                         f"a unique sysid ({ac.sysid} is also aircraft[{seen[ac.sysid]}])")
            seen[ac.sysid] = i
        leaders = [i for i, ac in enumerate(self.aircraft) if ac.role == "leader"]
        if len(leaders) != 1:
            where = f"aircraft[{leaders[1]}].role" if len(leaders) > 1 else "aircraft"
            raise ScenarioValueError(where, f"exactly one aircraft with role 'leader' (found {len(leaders)})")
        for i, a in enumerate(self.aircraft):
            for j in range(i):
                b = self.aircraft[j]
                d = math.dist((a.initial.x_m, a.initial.y_m, a.initial.h_m),
                              (b.initial.x_m, b.initial.y_m, b.initial.h_m))
                if d < self.min_separation_m:
                    raise ScenarioValueError(
                        f"aircraft[{i}].initial",
                        f"a start at least min_separation_m = {self.min_separation_m:g} m from "
                        f"aircraft[{j}] (is {d:.1f} m)")

    def _check_formations(self) -> None:
        if not self.formations:
            raise ScenarioValueError("formations", "at least one formation")
        followers = {ac.sysid for ac in self.followers()}
        fixed = {}
        for key, form in self.formations.items():
            if not key.strip():
                raise ScenarioValueError("formations", "non-blank formation names")
            if form.name and form.name != key:
                raise ScenarioValueError(f"formations.{key}.name", f"the formation's key {key!r}")
            for sysid in form.slots:
                if sysid not in followers:
                    raise ScenarioValueError(f"formations.{key}.slots.{sysid}",
                                             f"slots only for follower sysids {sorted(followers)}")
            for sysid in sorted(followers - set(form.slots)):
                raise ScenarioValueError(f"formations.{key}.slots.{sysid}",
                                         f"a slot for follower {sysid}")
            fixed[key] = form if form.name == key else replace(form, name=key)
        object.__setattr__(self, "formations", fixed)
        if self.initial_formation not in self.formations:
            raise ScenarioValueError("initial_formation",
                                     "one of the formations " + ", ".join(self.formations))

    def _check_faults(self) -> None:
        ids = {a.sysid for a in self.aircraft}
        for i, f in enumerate(self.faults):
            if f.sysid not in ids:
                raise ScenarioValueError(f"faults[{i}].sysid", "the sysid of one of the aircraft "
                                         + ", ".join(str(s) for s in sorted(ids)))

    def _check_schedule(self) -> None:
        last = 0.0
        for i, ch in enumerate(self.formation_changes):
            if ch.formation not in self.formations:
                raise ScenarioValueError(f"formation_changes[{i}].formation",
                                         "one of the formations " + ", ".join(self.formations))
            if ch.t_s <= last:
                raise ScenarioValueError(f"formation_changes[{i}].t_s",
                                         f"a time after the previous change ({last:g} s)")
            last = ch.t_s

    def leader(self) -> AircraftSpec:
        """The one aircraft with role 'leader'."""
        return next(ac for ac in self.aircraft if ac.role == "leader")

    def leader_condition(self) -> FlightCondition:
        """The leader's start: the origin's altitude plus its h (m MSL), and its speed (m/s)."""
        init = self.leader().initial
        return FlightCondition(self.origin.alt_m + init.h_m, init.speed_m_s)

    def followers(self) -> tuple[AircraftSpec, ...]:
        """The followers, in file order."""
        return tuple(ac for ac in self.aircraft if ac.role == "follower")

    def measured_follower(self) -> int | None:
        """The sysid of the follower the single-aircraft figures are about (:func:`measured_follower`)."""
        return measured_follower(a.sysid for a in self.followers())

    def aircraft_by_sysid(self, sysid: int) -> AircraftSpec:
        """The aircraft with MAVLink system id ``sysid``; KeyError if there is none."""
        for ac in self.aircraft:
            if ac.sysid == sysid:
                return ac
        raise KeyError(sysid)

    def formation_at(self, t_s: float) -> Formation:
        """The formation in force at simulation time ``t_s`` (s)."""
        changes = ((ch.t_s, ch.formation) for ch in self.formation_changes)
        return self.formations[in_force(self.initial_formation, changes, t_s)]


def in_force(initial, changes, t_s: float):
    """What is in force at ``t_s`` (s): ``initial``, or the value of the last of ``changes``
    ((t_s, value) pairs in time order) due by then."""
    current = initial
    for t, value in changes:
        if t <= t_s:
            current = value
    return current


def measured_follower(follower_sysids) -> int | None:
    """The measured follower, "Follower 2" (docs/model.md, "Follower 2"): the second follower
    by sysid (sysid 3 in the paper's scenario, the aircraft of its Table 7), the only one if
    there is one; None without followers."""
    ids = sorted(int(s) for s in follower_sysids)
    return ids[1] if len(ids) > 1 else (ids[0] if ids else None)


def resolve_scenario_path(path: str | Path) -> Path:
    """A path as given, or a bare name (``paper_wedge``) looked up in ``config/missions/``."""
    p = Path(path)
    if p.exists() or p.suffix or len(p.parts) > 1:
        return p
    return config_path("missions", f"{p.name}.yaml")


def scenario_from_mapping(data, source: str = "<scenario>") -> Scenario:
    """Validate already-parsed YAML data into a :class:`Scenario`; raises ConfigError."""
    try:
        return from_mapping(Scenario, data, source)
    except ConfigError as exc:
        inner = exc.__context__
        if isinstance(inner, ScenarioValueError):
            raise ConfigError(exc.source, _join(exc.key_path, inner.key_path), inner.expected) from None
        raise


def as_scenario(scenario: Scenario | str | Path) -> Scenario:
    """A Scenario as given, or loaded from a file or a name under config/missions/."""
    return scenario if isinstance(scenario, Scenario) else load_scenario(scenario)


def load_scenario(path: str | Path) -> Scenario:
    """Load and validate a scenario YAML file (or a name under ``config/missions/``).

    Raises :class:`~mission.configio.ConfigError` naming the file, key path and expectation.
    """
    p = resolve_scenario_path(path)
    return scenario_from_mapping(read_yaml(p), str(p))


def sensors_of(scenario: Scenario, sysid: int) -> str:
    """The sensor models aircraft ``sysid`` flies (mission.sensorsel): its own, else the
    scenario's, else the default."""
    own = scenario.aircraft_by_sysid(sysid).sensors
    return own or scenario.sensors or DEFAULT_SENSORS


def with_sensors(scenario: Scenario, sensors: str | None) -> Scenario:
    """``scenario`` with every aircraft on ``sensors`` (a ``--sensors`` choice); as it is for
    None."""
    if sensors is None:
        return scenario
    sensors_choice(sensors)
    return replace(scenario, sensors=sensors,
                   aircraft=tuple(replace(a, sensors=None) for a in scenario.aircraft))
