# Improved artificial potential field (docs/model.md, "Avoidance"; paper Eq. 23, Table 6). Loaded by
# gcs.apf.load_apf_config into frozen dataclasses; unknown keys are rejected.
# Units: metres, seconds, radians; local frame x north, y east, h up.

mode: predictive           # predictive (default: the improved field along predicted paths, in 3-D,
                           # docs/avoidance.md) | lookahead (geometric closest-approach shift) | paper (Eq. 23 at
                           # the current position, Table 6 literally)

# exp(-zeta * rho / L) in Eq. 23. docs/model.md fact (a): with rho in metres (L = 1 m, "metres") the factor
# is e^-40 at 100 m, i.e. no repulsion at all. "d0" uses L = the obstacle's influence radius d0, so
# the factor runs from 1 at the surface to e^-0.4 = 0.67 at d0. Applies to both modes.
exponent_distance: d0      # d0 | metres
min_rho_m: 1.0             # rho is floored here in Eq. 23 (inside the threat radius rho <= 0)

gains:                     # Table 6
  k_att: 0.8
  k_rep: 1.2
  d0_static_m: 200.0       # d01, influence radius of static obstacles
  d0_dynamic_m: 150.0      # d02, influence radius of moving obstacles
  n: 1.6
  zeta: 0.4

lookahead:
  horizon_s: 30.0          # predicted path looked at up to 30 s (6 km at 200 m/s): docs/model.md fact (b)
  full_weight_s: 20.0      # a threat's command ramps in from 0 at horizon_s to full at 20 s to go
  hold_after_s: 10.0       # ...and ramps out over 10 s after the closest approach
  samples: 41              # field samples along [-hold_after_s, horizon_s]
  clearance_static_m: 45.0    # aim the predicted closest approach this far from the surface (1.5x the 30 m safe distance; the leader passes obstacle 1 ~50 m clear without avoiding, docs/model.md)
  clearance_dynamic_m: 120.0
  on_axis_band_m: 100.0    # |predicted lateral miss| below this -> preferred-side rule
  default_side: left       # on-axis side when nothing else decides (the leader): left | right
  behind_speed_m_s: 5.0    # on axis with a mover crossing faster than this: pass behind it
  along_track_weight: 0.25 # share of the miss correction given to along-track shift (0: none)
  min_time_to_go_s: 5.0    # speed bias = along-track shift / max(time to go, this)

aircraft:                  # other aircraft as small moving obstacles (points)
  influence_m: 300.0       # d0 for aircraft pairs
  clearance_m: 200.0       # aim for this predicted separation
  min_separation_m: 100.0  # docs/model.md: every pair keeps >= 100 m
  head_on_side: right      # on-axis encounters: both alter to the right (rules of the air)

limits:
  max_lateral_m: 1500.0
  max_along_m: 500.0
  max_speed_bias_m_s: 20.0
  max_course_bias_rad: 1.0     # paper mode: course deflection clipped to +-1 rad
  course_lookahead_m: 1500.0   # L: lateral displacement <-> course bias, d = L tan(dchi)

predictive:                # the predictive improved field (gcs/apf_field.py, docs/avoidance.md)
  manoeuvre_margin: 2.0    # full weight from 2x the S-turn time that clears the widest threat
  samples: 21              # field samples along [-hold, horizon], plus the closest approach
  encounter_samples: 41    # and over each encounter: t* +- (radius + d0 + reach) / closing speed
  floor: 0.05              # below 0.05 d0 from the surface the repulsion continues linearly (C1)
  iterations: 25           # descent steps from each start, at most...
  tolerance_m: 1.0         # ...until no step moves a shift by more than this
  tie_fraction: 0.05       # minima within 5 % of the lowest energy are a tie (kept / preferred side)
  min_time_to_go_s: 5.0    # leader speed bias = along-track shift / max(time to go, this)
