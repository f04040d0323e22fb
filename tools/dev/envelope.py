"""Measure a JSBSim aircraft's speed envelope and acceleration capability (the f15's, or
``--model M``'s of config/aircraft/types.yaml) on a grid of altitudes and airspeeds, for the
ground station's formation-turn limits and trims (docs/turns.md, "Envelope").

At each (altitude, airspeed) the plant is trimmed level (1 g, wings level, as the vehicle
starts); a point that does not trim, or trims above ``--alpha-max-deg``, is outside the
envelope. From a trimmed point the plant then flies ``--hold-s`` seconds with the surfaces held
and the throttle at full power (the type's thrust 1), and again at idle; the acceleration it can pull is its
specific excess power over the last ``--window-s`` seconds (after the engines have spooled),
divided by the speed: ``a = (V dV/dt + g dh/dt) / V`` (m/s^2; positive at full power, negative
at idle).

    formation envelope [--model M] [--out config/aircraft/M_envelope.yaml]

writes one row per altitude: the speeds measured and, per speed, the trim throttle (MAVLink
thrust 0..1), the trim alpha, the two accelerations and the drag's rise with load factor
(null where the aircraft does not trim). The drag's rise, ``(D(n) / D(1) - 1) / (n^2 - 1)``, is
JSBSim's aerodynamic drag at the trimmed condition re-evaluated (not flown) at the alpha that
lifts 1.2 times the trim's lift: what a level turn or pull at load factor ``n`` adds to the drag
the trim thrust balances.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np
import yaml

from gcs.formation_turns import envelope_path
from mission.angles import G0_M_S2
from mission.atomicio import write_text_atomic
from mission.configio import ConfigError
from mission.scenario import DEFAULT_MODEL
from vehicle_sim.aircraft_types import aircraft_type
from vehicle_sim.plant import Plant, PlantError, PlantInit

ALTITUDES_M = (500.0, 1500.0, 3000.0, 4500.0, 6000.0, 7500.0, 9000.0, 10500.0, 12000.0)
SPEEDS_M_S = tuple(float(v) for v in range(80, 421, 20))
DRAG_RISE_AT_N = 1.2  # the load factor the drag's rise is measured at (a shift's, a turn's)


def _trimmed(alt_m: float, speed_m_s: float, model: str) -> Plant | None:
    plant = Plant(PlantInit(31.2, 121.5, alt_m, speed_m_s), aircraft=aircraft_type(model))
    try:
        plant.start()
    except PlantError:
        return None
    return plant


def _accel(alt_m: float, speed_m_s: float, thrust: float, hold_s: float,
           window_s: float, model: str) -> float | None:
    plant = _trimmed(alt_m, speed_m_s, model)
    if plant is None:
        return None
    s = plant.state
    ail, ele, rud = s.aileron_norm, plant.trim.elevator_norm, s.rudder_norm
    n = int(round(hold_s * plant.RATE_HZ))
    k0 = n - int(round(window_s * plant.RATE_HZ))
    e0 = t0 = None
    for k in range(n):
        plant.set_controls(ail, ele, rud, plant.aircraft.thrust_to_throttle(thrust))
        st = plant.step()
        if k == k0:
            e0, t0 = 0.5 * st.tas_m_s ** 2 + G0_M_S2 * st.alt_m, st.t_s
    st = plant.state
    e1 = 0.5 * st.tas_m_s ** 2 + G0_M_S2 * st.alt_m
    v_mean = 0.5 * (speed_m_s + st.tas_m_s)
    return (e1 - e0) / (st.t_s - t0) / v_mean


def _drag_rise(plant: Plant, n_ref: float = DRAG_RISE_AT_N) -> float | None:
    """(D(n) / D(1) - 1) / (n^2 - 1) of a trimmed ``plant`` (which it re-initialises) at the
    alpha that lifts ``n_ref`` times the trim's lift (lift taken linear in alpha over the
    degree above the trim, then measured there)."""
    a1 = plant.trim.alpha_rad
    step = math.radians(1.0)
    lift_1, drag_1 = plant.lift_drag_at_alpha(a1)
    lift_2, _ = plant.lift_drag_at_alpha(a1 + step)
    if not (lift_1 > 0.0 and drag_1 > 0.0 and lift_2 > lift_1):
        return None
    lift_n, drag_n = plant.lift_drag_at_alpha(a1 + (n_ref - 1.0) * lift_1 * step / (lift_2 - lift_1))
    n = lift_n / lift_1
    return (drag_n / drag_1 - 1.0) / (n * n - 1.0) if n > 1.0 else None


def measure(alt_m: float, alpha_max_rad: float, hold_s: float, window_s: float,
            model: str = DEFAULT_MODEL) -> dict:
    rows = []
    for v in SPEEDS_M_S:
        plant = _trimmed(alt_m, v, model)
        ok = plant is not None and plant.trim.alpha_rad <= alpha_max_rad
        rows.append({
            "speed_m_s": v,
            "trim_throttle": round(plant.trim.thrust, 4) if ok else None,
            "accel_max_m_s2": round(_accel(alt_m, v, 1.0, hold_s, window_s, model), 3)
            if ok else None,
            "accel_min_m_s2": round(_accel(alt_m, v, 0.0, hold_s, window_s, model), 3)
            if ok else None,
            "trim_alpha_deg": round(math.degrees(plant.trim.alpha_rad), 3) if ok else None,
        })
        rise = _drag_rise(plant) if ok else None
        rows[-1]["drag_rise"] = round(rise, 4) if rise is not None else None
    return {"alt_m": alt_m, "points": rows}


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("envelope", help="measure an aircraft's speed envelope and acceleration "
                       "(the table the GCS's formation-turn limits and trims read)",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--model", default=DEFAULT_MODEL,
                   help="the JSBSim aircraft, a key of config/aircraft/types.yaml (default "
                        "%(default)s)")
    p.add_argument("--out", help="where to write the table (default "
                                 "config/aircraft/<model>_envelope.yaml)")
    p.add_argument("--alpha-max-deg", type=float, default=10.0,
                   help="highest trim alpha counted inside the envelope (default %(default)s, the "
                        "follower controllers' alpha command limit)")
    p.add_argument("--hold-s", type=float, default=8.0, help="seconds flown per point (default 8)")
    p.add_argument("--window-s", type=float, default=3.0,
                   help="seconds averaged at the end of each hold (default 3)")
    p.set_defaults(func=run)
    return p


def run(a) -> int:
    try:
        aircraft_type(a.model)
    except ConfigError as exc:
        print(f"formation envelope: {exc}", file=sys.stderr)
        return 2
    table = [measure(h, math.radians(a.alpha_max_deg), a.hold_s, a.window_s, a.model)
             for h in ALTITUDES_M]
    for row in table:
        inside = [p["speed_m_s"] for p in row["points"] if p["trim_throttle"] is not None]
        print(f"{row['alt_m']:7.0f} m: trims {min(inside, default=np.nan):.0f}.."
              f"{max(inside, default=np.nan):.0f} m/s")
    head = (f"# The JSBSim {a.model}'s envelope, measured by `formation envelope --model {a.model}`\n"
            f"# (tools/dev/envelope.py): level 1-g trims with alpha <= {a.alpha_max_deg} deg; "
            f"accelerations from\n# {a.hold_s} s at full power / idle with the surfaces held, "
            f"the last {a.window_s} s averaged; the drag's rise with load factor at n = "
            f"{DRAG_RISE_AT_N}.\n# docs/turns.md, \"Envelope\".\n")
    body = yaml.safe_dump({"aircraft": a.model, "alpha_max_deg": a.alpha_max_deg,
                           "altitudes": table}, sort_keys=False, default_flow_style=None)
    out = Path(a.out or envelope_path(a.model))
    out.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out, head + body)
    print(f"wrote {out}")
    return 0
