# Sensor models (vehicle_sim/sensors; docs/vehicle.md, "Sensors and the navigation estimate").
# `preset` names the base ("ideal": the plant's truth, "default": u-blox M8-class GNSS, MEMS
# IMU, MS5611-class baro); any SensorParams field given here overrides it. The same values are
# the SIM_* parameters at run time.
preset: default
