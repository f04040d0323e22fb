"""Simulated ADS-B traffic: moving obstacles the vehicle reports as ADSB_VEHICLE messages."""

from __future__ import annotations

import math
from dataclasses import dataclass

from mission.adsb_emitter import DEFAULT_EMITTER, EMITTER_TYPES
from mission.framing import mavlink2
from mission.geodesy import GeoOrigin

from .msgfields import i32

ADSB_FLAGS = (mavlink2.ADSB_FLAGS_VALID_COORDS | mavlink2.ADSB_FLAGS_VALID_ALTITUDE
              | mavlink2.ADSB_FLAGS_VALID_HEADING | mavlink2.ADSB_FLAGS_VALID_VELOCITY
              | mavlink2.ADSB_FLAGS_VALID_CALLSIGN)


@dataclass(frozen=True)
class Traffic:
    """A moving obstacle broadcasting ADS-B: local start (m), velocity (m/s), top height (m);
    silent before ``appears_at_s`` (s), heard within ``range_m`` (m; None: the receiver's);
    ``emitter_type`` its ADSB_EMITTER_TYPE."""

    icao: int
    callsign: str
    x_m: float
    y_m: float
    h_m: float
    vx_m_s: float
    vy_m_s: float
    appears_at_s: float = 0.0
    range_m: float | None = None
    emitter_type: int = EMITTER_TYPES[DEFAULT_EMITTER]


class AdsbReceiver:
    """The ``traffic`` within ``range_m`` (m, horizontal) of the vehicle, placed at the
    vehicle's simulation time in the frame of ``origin``."""

    def __init__(self, traffic: tuple[Traffic, ...], range_m: float, origin: GeoOrigin):
        self.traffic = traffic
        self.range_m = range_m
        self.origin = origin

    def messages(self, t_s: float, xyh: tuple[float, float, float]) -> list[tuple]:
        """(ADSB_VEHICLE class, arguments) of each target in range at ``t_s`` (s) of a vehicle
        at ``xyh`` (local m)."""
        x, y, _h = xyh
        out = []
        for tr in self.traffic:
            if t_s < tr.appears_at_s:
                continue
            tx, ty = tr.x_m + tr.vx_m_s * t_s, tr.y_m + tr.vy_m_s * t_s
            if math.hypot(tx - x, ty - y) > (self.range_m if tr.range_m is None else tr.range_m):
                continue
            lat, lon, alt = self.origin.to_geodetic(tx, ty, tr.h_m)
            heading = math.degrees(math.atan2(tr.vy_m_s, tr.vx_m_s)) % 360.0
            out.append((mavlink2.MAVLink_adsb_vehicle_message, (
                tr.icao, i32(lat * 1e7), i32(lon * 1e7), mavlink2.ADSB_ALTITUDE_TYPE_GEOMETRIC,
                i32(alt * 1000), int(heading * 100) % 36000,
                min(int(math.hypot(tr.vx_m_s, tr.vy_m_s) * 100), 65535), 0,
                tr.callsign.encode()[:8], tr.emitter_type, 1,
                ADSB_FLAGS, 0)))
        return out
