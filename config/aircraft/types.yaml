# How the plant drives and reads each JSBSim aircraft (vehicle_sim/aircraft_types.py;
# docs/vehicle.md, "Aircraft types"). A scenario's aircraft `model:` is one of these keys; the
# onboard model must also read the type's XML (docs/vehicle.md, "The onboard model").
#   engines, tanks: how many the XML has (each engine is started, each tank read for fuel)
#   full_throttle_norm: fcs/throttle-cmd-norm at MAVLink thrust 1 (thrust maps linearly onto
#     0..this): the f15's F100s reach full afterburner at 2 (augmentation method 2); the A4's
#     J52 has none (1 = military power); the F4N's J79 afterburner switches on whole at 1.0,
#     so its thrust stops just below (0.99, dry)
#   surface_positions, surface_unit: the measured aileron, elevator and rudder positions and
#     their unit (norm: -1..1 as commanded; rad: deflections, normalised by the XML's travel)
#   fuel_kg_per_tank: fuel loaded in each tank at the start; null keeps the XML's
f15:
  engines: 2
  tanks: 2
  full_throttle_norm: 2.0
  surface_positions: [fcs/aileron-pos-norm, fcs/elevator-pos-norm, fcs/rudder-pos-norm]
  surface_unit: norm
  fuel_kg_per_tank: 1134.0
A4:
  engines: 1
  tanks: 1
  full_throttle_norm: 1.0
  surface_positions: [fcs/left-aileron-pos-rad, fcs/elevator-pos-rad, fcs/rudder-pos-rad]
  surface_unit: rad
  fuel_kg_per_tank: null
F4N:
  engines: 2
  tanks: 1
  full_throttle_norm: 0.99
  surface_positions: [fcs/left-aileron-pos-rad, fcs/elevator-pos-rad, fcs/rudder-pos-rad]
  surface_unit: rad
  fuel_kg_per_tank: null
