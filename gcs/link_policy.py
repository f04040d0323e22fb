"""The ground station's link-health policy (docs/architecture.md, "Links and their impairment").

Once a second of simulation time :meth:`LinkSupervisor.check`:

- counts a vehicle **lost** when nothing of it (a heartbeat or any message) arrived for
  ``heartbeat_timeout_s``, and back when it is heard again;
- when the **leader** has been lost for ``leader_dead_reckon_s`` puts every follower in a safe
  hold (CRUISE: wings level on its course, altitude and speed, which keeps the formation's
  geometry), and lets them rejoin when the leader is back;
- holds every other vehicle it hears in **GUIDED**, asking again at most once a second (a
  vehicle whose GCS-link failsafe fired is re-taken that way).

Each HEARTBEAT's mode goes through :meth:`LinkSupervisor.on_mode` (a change is logged; a vehicle
out of GUIDED is re-taken by :meth:`check`). Each STATUSTEXT goes through
:meth:`LinkSupervisor.on_statustext`: a vehicle's failsafe report becomes its
:class:`mission.failsafe_event.FailsafeEvent` in ``failsafes`` (a repeated report counted once).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from mission.failsafe_event import MAX_EVENTS, FailsafeEvent, from_statustext
from mission.modes import Mode, set_mode_command

from .config import GcsConfig

RETAKE_INTERVAL_S = 1.0  # GUIDED asked again at most this often per vehicle


@dataclass
class VehicleStatus:
    sysid: int
    mode: int | None = None
    lost: bool = False
    lost_since_s: float | None = None
    last_setpoint_s: float | None = None
    mode_request_s: float = -1e9
    stream_request_s: float = -1e9


class LinkSupervisor:
    """``event(t_s, text)`` logs what happened; ``disengage(sysid)`` tells the guidance that a
    vehicle must be taken over afresh (lost, put in hold, or re-taken in GUIDED)."""

    def __init__(self, cfg: GcsConfig, links: dict, leader_sysid: int,
                 follower_ids: tuple[int, ...], event: Callable[[float, str], None],
                 disengage: Callable[[int], None]):
        self.cfg = cfg
        self.links = links
        self.leader_sysid = leader_sysid
        self.follower_ids = follower_ids
        self.status = {sysid: VehicleStatus(sysid) for sysid in links}
        self.holding = False  # followers in safe hold because the leader is lost
        # the vehicles' failsafes as they report them, in the order heard (the latest MAX_EVENTS)
        self._failsafes: dict[FailsafeEvent, None] = {}
        self._event = event
        self._disengage = disengage

    def on_mode(self, sysid: int, custom_mode: int, now_s: float) -> None:
        """A HEARTBEAT of ``sysid`` reporting ``custom_mode``."""
        st = self.status[sysid]
        if st.mode is not None and custom_mode != st.mode:
            self._event(now_s, f"{sysid}: mode {st.mode} -> {custom_mode}")
        st.mode = custom_mode

    @property
    def failsafes(self) -> list[FailsafeEvent]:
        """The vehicles' failsafes decoded from their STATUSTEXTs, each once, in the order
        heard."""
        return list(self._failsafes)

    def on_statustext(self, sysid: int, text: str | bytes) -> None:
        """A STATUSTEXT of ``sysid``: kept in ``failsafes`` if it reports a failsafe not
        already reported."""
        event = from_statustext(sysid, text)
        if event is None or event in self._failsafes:
            return
        self._failsafes[event] = None
        if len(self._failsafes) > MAX_EVENTS:
            del self._failsafes[next(iter(self._failsafes))]

    def check(self, now_s: float) -> None:
        for sysid, link in self.links.items():
            st = self.status[sysid]
            # heard = a heartbeat or any other message of that vehicle: with 50 Hz telemetry a
            # lossy link (20 %) is not mistaken for a dead one, as 1 Hz heartbeats alone would be
            # (three in a row lost: 0.8 % of the seconds)
            hb = link.health.last_heartbeat_s
            if hb is not None and link.health.last_message_s is not None:
                hb = max(hb, link.health.last_message_s)
            lost = hb is None or now_s - hb > self.cfg.heartbeat_timeout_s
            if lost and not st.lost and hb is not None:
                st.lost, st.lost_since_s = True, now_s
                self._event(now_s, f"link to {sysid} lost")
                self._disengage(sysid)
            elif not lost and st.lost:
                st.lost, st.lost_since_s = False, None
                self._event(now_s, f"link to {sysid} back")
        self._leader_loss(now_s)
        for sysid, link in self.links.items():
            st = self.status[sysid]
            if self.holding and sysid != self.leader_sysid:
                continue  # followers stay in their safe hold until the leader is back
            if not st.lost and st.mode is not None and st.mode != Mode.GUIDED \
                    and now_s - st.mode_request_s > RETAKE_INTERVAL_S:
                link.send(set_mode_command(sysid, Mode.GUIDED))
                st.mode_request_s = now_s
                self._disengage(sysid)

    def _leader_loss(self, now_s: float) -> None:
        ls = self.status[self.leader_sysid]
        if ls.lost and not self.holding and now_s - ls.lost_since_s >= self.cfg.leader_dead_reckon_s:
            self.holding = True
            self._event(now_s, "leader lost: followers to safe hold (CRUISE)")
            for sysid in self.follower_ids:
                if not self.status[sysid].lost:
                    self.links[sysid].send(set_mode_command(sysid, Mode.CRUISE))
                self._disengage(sysid)
        elif self.holding and not ls.lost:
            self.holding = False
            self._event(now_s, "leader back: followers rejoin")
