# The JSBSim F4N's envelope, measured by `formation envelope --model F4N`
# (tools/dev/envelope.py): level 1-g trims with alpha <= 10.0 deg; accelerations from
# 8.0 s at full power / idle with the surfaces held, the last 3.0 s averaged; the drag's rise with load factor at n = 1.2.
# docs/turns.md, "Envelope".
aircraft: F4N
alpha_max_deg: 10.0
altitudes:
- alt_m: 500.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 100.0, trim_throttle: 0.5406, accel_max_m_s2: 2.566, accel_min_m_s2: -0.982,
    trim_alpha_deg: 9.01, drag_rise: 0.6779}
  - {speed_m_s: 120.0, trim_throttle: 0.5253, accel_max_m_s2: 2.703, accel_min_m_s2: -0.964,
    trim_alpha_deg: 5.92, drag_rise: 0.5339}
  - {speed_m_s: 140.0, trim_throttle: 0.5347, accel_max_m_s2: 2.759, accel_min_m_s2: -1.033,
    trim_alpha_deg: 4.02, drag_rise: 0.4036}
  - {speed_m_s: 160.0, trim_throttle: 0.5508, accel_max_m_s2: 2.726, accel_min_m_s2: -1.12,
    trim_alpha_deg: 2.775, drag_rise: 0.2993}
  - {speed_m_s: 180.0, trim_throttle: 0.5776, accel_max_m_s2: 2.631, accel_min_m_s2: -1.248,
    trim_alpha_deg: 1.916, drag_rise: 0.2214}
  - {speed_m_s: 200.0, trim_throttle: 0.611, accel_max_m_s2: 2.521, accel_min_m_s2: -1.409,
    trim_alpha_deg: 1.3, drag_rise: 0.1653}
  - {speed_m_s: 220.0, trim_throttle: 0.6446, accel_max_m_s2: 2.393, accel_min_m_s2: -1.598,
    trim_alpha_deg: 0.842, drag_rise: 0.1252}
  - {speed_m_s: 240.0, trim_throttle: 0.6799, accel_max_m_s2: 2.234, accel_min_m_s2: -1.809,
    trim_alpha_deg: 0.493, drag_rise: 0.0964}
  - {speed_m_s: 260.0, trim_throttle: 0.7169, accel_max_m_s2: 2.049, accel_min_m_s2: -2.042,
    trim_alpha_deg: 0.221, drag_rise: 0.0755}
  - {speed_m_s: 280.0, trim_throttle: 0.7751, accel_max_m_s2: 1.49, accel_min_m_s2: -2.329,
    trim_alpha_deg: 0.003, drag_rise: 0.0568}
  - {speed_m_s: 300.0, trim_throttle: 0.8813, accel_max_m_s2: 0.822, accel_min_m_s2: -2.747,
    trim_alpha_deg: -0.171, drag_rise: 0.0196}
  - {speed_m_s: 320.0, trim_throttle: 0.9891, accel_max_m_s2: 0.078, accel_min_m_s2: -3.39,
    trim_alpha_deg: -0.314, drag_rise: 0.0078}
  - {speed_m_s: 340.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 360.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 380.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 400.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 420.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
- alt_m: 1500.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 100.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 120.0, trim_throttle: 0.5562, accel_max_m_s2: 2.328, accel_min_m_s2: -0.982,
    trim_alpha_deg: 6.651, drag_rise: 0.5745}
  - {speed_m_s: 140.0, trim_throttle: 0.5568, accel_max_m_s2: 2.419, accel_min_m_s2: -1.026,
    trim_alpha_deg: 4.564, drag_rise: 0.4444}
  - {speed_m_s: 160.0, trim_throttle: 0.5671, accel_max_m_s2: 2.421, accel_min_m_s2: -1.088,
    trim_alpha_deg: 3.195, drag_rise: 0.3357}
  - {speed_m_s: 180.0, trim_throttle: 0.5894, accel_max_m_s2: 2.359, accel_min_m_s2: -1.195,
    trim_alpha_deg: 2.25, drag_rise: 0.2518}
  - {speed_m_s: 200.0, trim_throttle: 0.6193, accel_max_m_s2: 2.28, accel_min_m_s2: -1.335,
    trim_alpha_deg: 1.571, drag_rise: 0.1897}
  - {speed_m_s: 220.0, trim_throttle: 0.6496, accel_max_m_s2: 2.181, accel_min_m_s2: -1.502,
    trim_alpha_deg: 1.067, drag_rise: 0.1445}
  - {speed_m_s: 240.0, trim_throttle: 0.6826, accel_max_m_s2: 2.051, accel_min_m_s2: -1.691,
    trim_alpha_deg: 0.682, drag_rise: 0.1117}
  - {speed_m_s: 260.0, trim_throttle: 0.7174, accel_max_m_s2: 1.883, accel_min_m_s2: -1.902,
    trim_alpha_deg: 0.382, drag_rise: 0.0877}
  - {speed_m_s: 280.0, trim_throttle: 0.7806, accel_max_m_s2: 1.372, accel_min_m_s2: -2.136,
    trim_alpha_deg: 0.143, drag_rise: 0.0648}
  - {speed_m_s: 300.0, trim_throttle: 0.882, accel_max_m_s2: 0.775, accel_min_m_s2: -2.606,
    trim_alpha_deg: -0.051, drag_rise: 0.039}
  - {speed_m_s: 320.0, trim_throttle: 0.9882, accel_max_m_s2: 0.081, accel_min_m_s2: -3.22,
    trim_alpha_deg: -0.209, drag_rise: 0.0115}
  - {speed_m_s: 340.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 360.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 380.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 400.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 420.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
- alt_m: 3000.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 100.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 120.0, trim_throttle: 0.6153, accel_max_m_s2: 1.757, accel_min_m_s2: -1.02,
    trim_alpha_deg: 7.92, drag_rise: 0.6343}
  - {speed_m_s: 140.0, trim_throttle: 0.6011, accel_max_m_s2: 1.897, accel_min_m_s2: -1.022,
    trim_alpha_deg: 5.514, drag_rise: 0.5083}
  - {speed_m_s: 160.0, trim_throttle: 0.6013, accel_max_m_s2: 1.947, accel_min_m_s2: -1.053,
    trim_alpha_deg: 3.929, drag_rise: 0.3957}
  - {speed_m_s: 180.0, trim_throttle: 0.6157, accel_max_m_s2: 1.929, accel_min_m_s2: -1.128,
    trim_alpha_deg: 2.833, drag_rise: 0.3038}
  - {speed_m_s: 200.0, trim_throttle: 0.6388, accel_max_m_s2: 1.894, accel_min_m_s2: -1.238,
    trim_alpha_deg: 2.045, drag_rise: 0.2328}
  - {speed_m_s: 220.0, trim_throttle: 0.6639, accel_max_m_s2: 1.835, accel_min_m_s2: -1.373,
    trim_alpha_deg: 1.46, drag_rise: 0.1794}
  - {speed_m_s: 240.0, trim_throttle: 0.6929, accel_max_m_s2: 1.745, accel_min_m_s2: -1.532,
    trim_alpha_deg: 1.013, drag_rise: 0.1397}
  - {speed_m_s: 260.0, trim_throttle: 0.7243, accel_max_m_s2: 1.581, accel_min_m_s2: -1.711,
    trim_alpha_deg: 0.665, drag_rise: 0.1102}
  - {speed_m_s: 280.0, trim_throttle: 0.7956, accel_max_m_s2: 1.157, accel_min_m_s2: -1.913,
    trim_alpha_deg: 0.386, drag_rise: 0.0791}
  - {speed_m_s: 300.0, trim_throttle: 0.8908, accel_max_m_s2: 0.648, accel_min_m_s2: -2.394,
    trim_alpha_deg: 0.16, drag_rise: 0.0552}
  - {speed_m_s: 320.0, trim_throttle: 0.9913, accel_max_m_s2: 0.055, accel_min_m_s2: -2.965,
    trim_alpha_deg: -0.026, drag_rise: 0.0371}
  - {speed_m_s: 340.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 360.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 380.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 400.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 420.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
- alt_m: 4500.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 100.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 120.0, trim_throttle: 0.6705, accel_max_m_s2: 1.291, accel_min_m_s2: -1.015,
    trim_alpha_deg: 9.436, drag_rise: 0.6914}
  - {speed_m_s: 140.0, trim_throttle: 0.6418, accel_max_m_s2: 1.467, accel_min_m_s2: -0.984,
    trim_alpha_deg: 6.653, drag_rise: 0.5735}
  - {speed_m_s: 160.0, trim_throttle: 0.6341, accel_max_m_s2: 1.551, accel_min_m_s2: -1.0,
    trim_alpha_deg: 4.812, drag_rise: 0.461}
  - {speed_m_s: 180.0, trim_throttle: 0.6431, accel_max_m_s2: 1.567, accel_min_m_s2: -1.062,
    trim_alpha_deg: 3.536, drag_rise: 0.3634}
  - {speed_m_s: 200.0, trim_throttle: 0.6604, accel_max_m_s2: 1.569, accel_min_m_s2: -1.157,
    trim_alpha_deg: 2.617, drag_rise: 0.2842}
  - {speed_m_s: 220.0, trim_throttle: 0.6795, accel_max_m_s2: 1.543, accel_min_m_s2: -1.264,
    trim_alpha_deg: 1.934, drag_rise: 0.2223}
  - {speed_m_s: 240.0, trim_throttle: 0.7036, accel_max_m_s2: 1.487, accel_min_m_s2: -1.393,
    trim_alpha_deg: 1.413, drag_rise: 0.1749}
  - {speed_m_s: 260.0, trim_throttle: 0.7307, accel_max_m_s2: 1.323, accel_min_m_s2: -1.543,
    trim_alpha_deg: 1.006, drag_rise: 0.1389}
  - {speed_m_s: 280.0, trim_throttle: 0.8113, accel_max_m_s2: 0.966, accel_min_m_s2: -1.785,
    trim_alpha_deg: 0.68, drag_rise: 0.0969}
  - {speed_m_s: 300.0, trim_throttle: 0.9008, accel_max_m_s2: 0.534, accel_min_m_s2: -2.21,
    trim_alpha_deg: 0.416, drag_rise: 0.0685}
  - {speed_m_s: 320.0, trim_throttle: 0.9964, accel_max_m_s2: 0.021, accel_min_m_s2: -2.711,
    trim_alpha_deg: 0.199, drag_rise: 0.0493}
  - {speed_m_s: 340.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 360.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 380.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 400.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 420.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
- alt_m: 6000.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 100.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 120.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 140.0, trim_throttle: 0.7013, accel_max_m_s2: 1.033, accel_min_m_s2: -0.965,
    trim_alpha_deg: 8.027, drag_rise: 0.6376}
  - {speed_m_s: 160.0, trim_throttle: 0.6838, accel_max_m_s2: 1.143, accel_min_m_s2: -0.968,
    trim_alpha_deg: 5.881, drag_rise: 0.5294}
  - {speed_m_s: 180.0, trim_throttle: 0.6864, accel_max_m_s2: 1.184, accel_min_m_s2: -1.018,
    trim_alpha_deg: 4.389, drag_rise: 0.4297}
  - {speed_m_s: 200.0, trim_throttle: 0.6953, accel_max_m_s2: 1.219, accel_min_m_s2: -1.096,
    trim_alpha_deg: 3.312, drag_rise: 0.3441}
  - {speed_m_s: 220.0, trim_throttle: 0.7069, accel_max_m_s2: 1.223, accel_min_m_s2: -1.175,
    trim_alpha_deg: 2.511, drag_rise: 0.2741}
  - {speed_m_s: 240.0, trim_throttle: 0.7251, accel_max_m_s2: 1.197, accel_min_m_s2: -1.276,
    trim_alpha_deg: 1.9, drag_rise: 0.2187}
  - {speed_m_s: 260.0, trim_throttle: 0.7564, accel_max_m_s2: 1.044, accel_min_m_s2: -1.396,
    trim_alpha_deg: 1.421, drag_rise: 0.1707}
  - {speed_m_s: 280.0, trim_throttle: 0.8361, accel_max_m_s2: 0.744, accel_min_m_s2: -1.667,
    trim_alpha_deg: 1.038, drag_rise: 0.1195}
  - {speed_m_s: 300.0, trim_throttle: 0.9219, accel_max_m_s2: 0.375, accel_min_m_s2: -2.048,
    trim_alpha_deg: 0.728, drag_rise: 0.0852}
  - {speed_m_s: 320.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 340.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 360.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 380.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 400.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 420.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
- alt_m: 7500.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 100.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 120.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 140.0, trim_throttle: 0.7682, accel_max_m_s2: 0.677, accel_min_m_s2: -0.948,
    trim_alpha_deg: 9.69, drag_rise: 0.6984}
  - {speed_m_s: 160.0, trim_throttle: 0.7352, accel_max_m_s2: 0.813, accel_min_m_s2: -0.929,
    trim_alpha_deg: 7.181, drag_rise: 0.5986}
  - {speed_m_s: 180.0, trim_throttle: 0.7265, accel_max_m_s2: 0.88, accel_min_m_s2: -0.955,
    trim_alpha_deg: 5.429, drag_rise: 0.5007}
  - {speed_m_s: 200.0, trim_throttle: 0.7205, accel_max_m_s2: 0.953, accel_min_m_s2: -0.997,
    trim_alpha_deg: 4.162, drag_rise: 0.4117}
  - {speed_m_s: 220.0, trim_throttle: 0.7205, accel_max_m_s2: 0.99, accel_min_m_s2: -1.037,
    trim_alpha_deg: 3.218, drag_rise: 0.3353}
  - {speed_m_s: 240.0, trim_throttle: 0.7294, accel_max_m_s2: 0.997, accel_min_m_s2: -1.099,
    trim_alpha_deg: 2.496, drag_rise: 0.2721}
  - {speed_m_s: 260.0, trim_throttle: 0.7716, accel_max_m_s2: 0.844, accel_min_m_s2: -1.195,
    trim_alpha_deg: 1.93, drag_rise: 0.2082}
  - {speed_m_s: 280.0, trim_throttle: 0.8527, accel_max_m_s2: 0.586, accel_min_m_s2: -1.502,
    trim_alpha_deg: 1.477, drag_rise: 0.1483}
  - {speed_m_s: 300.0, trim_throttle: 0.9382, accel_max_m_s2: 0.263, accel_min_m_s2: -1.862,
    trim_alpha_deg: 1.111, drag_rise: 0.1068}
  - {speed_m_s: 320.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 340.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 360.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 380.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 400.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 420.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
- alt_m: 9000.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 100.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 120.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 140.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 160.0, trim_throttle: 0.8116, accel_max_m_s2: 0.48, accel_min_m_s2: -0.907,
    trim_alpha_deg: 8.771, drag_rise: 0.6655}
  - {speed_m_s: 180.0, trim_throttle: 0.7878, accel_max_m_s2: 0.573, accel_min_m_s2: -0.911,
    trim_alpha_deg: 6.707, drag_rise: 0.5736}
  - {speed_m_s: 200.0, trim_throttle: 0.7597, accel_max_m_s2: 0.681, accel_min_m_s2: -0.909,
    trim_alpha_deg: 5.208, drag_rise: 0.4852}
  - {speed_m_s: 220.0, trim_throttle: 0.7436, accel_max_m_s2: 0.751, accel_min_m_s2: -0.909,
    trim_alpha_deg: 4.088, drag_rise: 0.405}
  - {speed_m_s: 240.0, trim_throttle: 0.7391, accel_max_m_s2: 0.788, accel_min_m_s2: -0.931,
    trim_alpha_deg: 3.231, drag_rise: 0.3354}
  - {speed_m_s: 260.0, trim_throttle: 0.7985, accel_max_m_s2: 0.63, accel_min_m_s2: -1.066,
    trim_alpha_deg: 2.557, drag_rise: 0.254}
  - {speed_m_s: 280.0, trim_throttle: 0.8821, accel_max_m_s2: 0.404, accel_min_m_s2: -1.361,
    trim_alpha_deg: 2.02, drag_rise: 0.1846}
  - {speed_m_s: 300.0, trim_throttle: 0.9679, accel_max_m_s2: 0.12, accel_min_m_s2: -1.705,
    trim_alpha_deg: 1.584, drag_rise: 0.1349}
  - {speed_m_s: 320.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 340.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 360.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 380.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 400.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 420.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
- alt_m: 10500.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 100.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 120.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 140.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 160.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 180.0, trim_throttle: 0.8568, accel_max_m_s2: 0.321, accel_min_m_s2: -0.864,
    trim_alpha_deg: 8.284, drag_rise: 0.6453}
  - {speed_m_s: 200.0, trim_throttle: 0.806, accel_max_m_s2: 0.45, accel_min_m_s2: -0.821,
    trim_alpha_deg: 6.504, drag_rise: 0.5615}
  - {speed_m_s: 220.0, trim_throttle: 0.774, accel_max_m_s2: 0.542, accel_min_m_s2: -0.796,
    trim_alpha_deg: 5.169, drag_rise: 0.4812}
  - {speed_m_s: 240.0, trim_throttle: 0.7594, accel_max_m_s2: 0.577, accel_min_m_s2: -0.793,
    trim_alpha_deg: 4.146, drag_rise: 0.408}
  - {speed_m_s: 260.0, trim_throttle: 0.8289, accel_max_m_s2: 0.448, accel_min_m_s2: -0.954,
    trim_alpha_deg: 3.339, drag_rise: 0.3089}
  - {speed_m_s: 280.0, trim_throttle: 0.9085, accel_max_m_s2: 0.263, accel_min_m_s2: -1.207,
    trim_alpha_deg: 2.695, drag_rise: 0.23}
  - {speed_m_s: 300.0, trim_throttle: 0.9879, accel_max_m_s2: 0.04, accel_min_m_s2: -1.507,
    trim_alpha_deg: 2.174, drag_rise: 0.171}
  - {speed_m_s: 320.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 340.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 360.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 380.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 400.0, trim_throttle: 0.984, accel_max_m_s2: 0.089, accel_min_m_s2: -2.512,
    trim_alpha_deg: 0.635, drag_rise: 0.0743}
  - {speed_m_s: 420.0, trim_throttle: 0.9662, accel_max_m_s2: 0.185, accel_min_m_s2: -2.585,
    trim_alpha_deg: 0.45, drag_rise: 0.0672}
- alt_m: 12000.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 100.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 120.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 140.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 160.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 180.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 200.0, trim_throttle: 0.8948, accel_max_m_s2: 0.193, accel_min_m_s2: -0.767,
    trim_alpha_deg: 8.372, drag_rise: 0.6474}
  - {speed_m_s: 220.0, trim_throttle: 0.8393, accel_max_m_s2: 0.304, accel_min_m_s2: -0.717,
    trim_alpha_deg: 6.734, drag_rise: 0.5721}
  - {speed_m_s: 240.0, trim_throttle: 0.8098, accel_max_m_s2: 0.361, accel_min_m_s2: -0.688,
    trim_alpha_deg: 5.472, drag_rise: 0.4972}
  - {speed_m_s: 260.0, trim_throttle: 0.8657, accel_max_m_s2: 0.281, accel_min_m_s2: -0.821,
    trim_alpha_deg: 4.475, drag_rise: 0.391}
  - {speed_m_s: 280.0, trim_throttle: 0.9355, accel_max_m_s2: 0.148, accel_min_m_s2: -1.015,
    trim_alpha_deg: 3.679, drag_rise: 0.3014}
  - {speed_m_s: 300.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 320.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 340.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 360.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 380.0, trim_throttle: 0.9914, accel_max_m_s2: 0.035, accel_min_m_s2: -1.903,
    trim_alpha_deg: 1.394, drag_rise: 0.1167}
  - {speed_m_s: 400.0, trim_throttle: 0.9577, accel_max_m_s2: 0.19, accel_min_m_s2: -1.966,
    trim_alpha_deg: 1.128, drag_rise: 0.1052}
  - {speed_m_s: 420.0, trim_throttle: 0.9426, accel_max_m_s2: 0.255, accel_min_m_s2: -2.014,
    trim_alpha_deg: 0.899, drag_rise: 0.0946}
