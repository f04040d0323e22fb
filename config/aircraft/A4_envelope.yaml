# The JSBSim A4's envelope, measured by `formation envelope --model A4`
# (tools/dev/envelope.py): level 1-g trims with alpha <= 10.0 deg; accelerations from
# 8.0 s at full power / idle with the surfaces held, the last 3.0 s averaged; the drag's rise with load factor at n = 1.2.
# docs/turns.md, "Envelope".
aircraft: A4
alpha_max_deg: 10.0
altitudes:
- alt_m: 500.0
  points:
  - {speed_m_s: 80.0, trim_throttle: 0.3237, accel_max_m_s2: 6.258, accel_min_m_s2: -0.633,
    trim_alpha_deg: 9.608, drag_rise: 0.5685}
  - {speed_m_s: 100.0, trim_throttle: 0.3355, accel_max_m_s2: 6.287, accel_min_m_s2: -0.69,
    trim_alpha_deg: 5.697, drag_rise: 0.3915}
  - {speed_m_s: 120.0, trim_throttle: 0.3728, accel_max_m_s2: 6.158, accel_min_m_s2: -0.852,
    trim_alpha_deg: 3.552, drag_rise: 0.2584}
  - {speed_m_s: 140.0, trim_throttle: 0.4162, accel_max_m_s2: 5.922, accel_min_m_s2: -1.078,
    trim_alpha_deg: 2.253, drag_rise: 0.1704}
  - {speed_m_s: 160.0, trim_throttle: 0.4529, accel_max_m_s2: 5.636, accel_min_m_s2: -1.294,
    trim_alpha_deg: 1.409, drag_rise: 0.115}
  - {speed_m_s: 180.0, trim_throttle: 0.4932, accel_max_m_s2: 5.377, accel_min_m_s2: -1.529,
    trim_alpha_deg: 0.83, drag_rise: 0.0799}
  - {speed_m_s: 200.0, trim_throttle: 0.5355, accel_max_m_s2: 5.087, accel_min_m_s2: -1.795,
    trim_alpha_deg: 0.414, drag_rise: 0.0574}
  - {speed_m_s: 220.0, trim_throttle: 0.575, accel_max_m_s2: 4.763, accel_min_m_s2: -2.088,
    trim_alpha_deg: 0.106, drag_rise: 0.0424}
  - {speed_m_s: 240.0, trim_throttle: 0.6182, accel_max_m_s2: 4.361, accel_min_m_s2: -2.415,
    trim_alpha_deg: -0.13, drag_rise: 0.0209}
  - {speed_m_s: 260.0, trim_throttle: 0.664, accel_max_m_s2: 3.391, accel_min_m_s2: -2.776,
    trim_alpha_deg: -0.315, drag_rise: 0.0073}
  - {speed_m_s: 280.0, trim_throttle: 0.7299, accel_max_m_s2: 2.343, accel_min_m_s2: -3.167,
    trim_alpha_deg: -0.462, drag_rise: 0.0042}
  - {speed_m_s: 300.0, trim_throttle: 0.8465, accel_max_m_s2: 1.324, accel_min_m_s2: -3.494,
    trim_alpha_deg: -0.58, drag_rise: 0.002}
  - {speed_m_s: 320.0, trim_throttle: 0.9634, accel_max_m_s2: 0.313, accel_min_m_s2: -3.991,
    trim_alpha_deg: -0.677, drag_rise: 0.0009}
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
  - {speed_m_s: 100.0, trim_throttle: 0.3563, accel_max_m_s2: 5.665, accel_min_m_s2: -0.721,
    trim_alpha_deg: 6.418, drag_rise: 0.4303}
  - {speed_m_s: 120.0, trim_throttle: 0.3866, accel_max_m_s2: 5.598, accel_min_m_s2: -0.851,
    trim_alpha_deg: 4.056, drag_rise: 0.2913}
  - {speed_m_s: 140.0, trim_throttle: 0.4245, accel_max_m_s2: 5.417, accel_min_m_s2: -1.048,
    trim_alpha_deg: 2.625, drag_rise: 0.1954}
  - {speed_m_s: 160.0, trim_throttle: 0.4583, accel_max_m_s2: 5.179, accel_min_m_s2: -1.231,
    trim_alpha_deg: 1.694, drag_rise: 0.1331}
  - {speed_m_s: 180.0, trim_throttle: 0.4964, accel_max_m_s2: 4.964, accel_min_m_s2: -1.442,
    trim_alpha_deg: 1.055, drag_rise: 0.093}
  - {speed_m_s: 200.0, trim_throttle: 0.5369, accel_max_m_s2: 4.735, accel_min_m_s2: -1.684,
    trim_alpha_deg: 0.597, drag_rise: 0.0669}
  - {speed_m_s: 220.0, trim_throttle: 0.5745, accel_max_m_s2: 4.456, accel_min_m_s2: -1.951,
    trim_alpha_deg: 0.257, drag_rise: 0.0495}
  - {speed_m_s: 240.0, trim_throttle: 0.6125, accel_max_m_s2: 4.119, accel_min_m_s2: -2.238,
    trim_alpha_deg: -0.001, drag_rise: 0.0375}
  - {speed_m_s: 260.0, trim_throttle: 0.6573, accel_max_m_s2: 3.21, accel_min_m_s2: -2.574,
    trim_alpha_deg: -0.205, drag_rise: 0.0113}
  - {speed_m_s: 280.0, trim_throttle: 0.7333, accel_max_m_s2: 2.245, accel_min_m_s2: -2.922,
    trim_alpha_deg: -0.367, drag_rise: 0.0057}
  - {speed_m_s: 300.0, trim_throttle: 0.8485, accel_max_m_s2: 1.277, accel_min_m_s2: -3.25,
    trim_alpha_deg: -0.498, drag_rise: 0.0029}
  - {speed_m_s: 320.0, trim_throttle: 0.9639, accel_max_m_s2: 0.303, accel_min_m_s2: -3.874,
    trim_alpha_deg: -0.605, drag_rise: 0.0015}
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
  - {speed_m_s: 100.0, trim_throttle: 0.3958, accel_max_m_s2: 4.702, accel_min_m_s2: -0.777,
    trim_alpha_deg: 7.676, drag_rise: 0.4905}
  - {speed_m_s: 120.0, trim_throttle: 0.4146, accel_max_m_s2: 4.721, accel_min_m_s2: -0.859,
    trim_alpha_deg: 4.936, drag_rise: 0.3462}
  - {speed_m_s: 140.0, trim_throttle: 0.4429, accel_max_m_s2: 4.62, accel_min_m_s2: -1.01,
    trim_alpha_deg: 3.274, drag_rise: 0.2391}
  - {speed_m_s: 160.0, trim_throttle: 0.4716, accel_max_m_s2: 4.451, accel_min_m_s2: -1.149,
    trim_alpha_deg: 2.192, drag_rise: 0.1659}
  - {speed_m_s: 180.0, trim_throttle: 0.506, accel_max_m_s2: 4.297, accel_min_m_s2: -1.325,
    trim_alpha_deg: 1.449, drag_rise: 0.1172}
  - {speed_m_s: 200.0, trim_throttle: 0.543, accel_max_m_s2: 4.132, accel_min_m_s2: -1.53,
    trim_alpha_deg: 0.916, drag_rise: 0.0848}
  - {speed_m_s: 220.0, trim_throttle: 0.5781, accel_max_m_s2: 3.937, accel_min_m_s2: -1.76,
    trim_alpha_deg: 0.522, drag_rise: 0.0629}
  - {speed_m_s: 240.0, trim_throttle: 0.614, accel_max_m_s2: 3.658, accel_min_m_s2: -2.011,
    trim_alpha_deg: 0.221, drag_rise: 0.0478}
  - {speed_m_s: 260.0, trim_throttle: 0.6506, accel_max_m_s2: 2.892, accel_min_m_s2: -2.285,
    trim_alpha_deg: -0.013, drag_rise: 0.0359}
  - {speed_m_s: 280.0, trim_throttle: 0.7419, accel_max_m_s2: 2.045, accel_min_m_s2: -2.578,
    trim_alpha_deg: -0.202, drag_rise: 0.0101}
  - {speed_m_s: 300.0, trim_throttle: 0.8551, accel_max_m_s2: 1.161, accel_min_m_s2: -3.013,
    trim_alpha_deg: -0.354, drag_rise: 0.0047}
  - {speed_m_s: 320.0, trim_throttle: 0.9686, accel_max_m_s2: 0.254, accel_min_m_s2: -3.687,
    trim_alpha_deg: -0.479, drag_rise: 0.0026}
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
  - {speed_m_s: 100.0, trim_throttle: 0.4143, accel_max_m_s2: 3.932, accel_min_m_s2: -0.736,
    trim_alpha_deg: 9.19, drag_rise: 0.5516}
  - {speed_m_s: 120.0, trim_throttle: 0.4227, accel_max_m_s2: 4.008, accel_min_m_s2: -0.776,
    trim_alpha_deg: 5.999, drag_rise: 0.4067}
  - {speed_m_s: 140.0, trim_throttle: 0.4461, accel_max_m_s2: 3.962, accel_min_m_s2: -0.885,
    trim_alpha_deg: 4.059, drag_rise: 0.2905}
  - {speed_m_s: 160.0, trim_throttle: 0.4759, accel_max_m_s2: 3.843, accel_min_m_s2: -1.017,
    trim_alpha_deg: 2.794, drag_rise: 0.2062}
  - {speed_m_s: 180.0, trim_throttle: 0.5118, accel_max_m_s2: 3.735, accel_min_m_s2: -1.187,
    trim_alpha_deg: 1.925, drag_rise: 0.1478}
  - {speed_m_s: 200.0, trim_throttle: 0.548, accel_max_m_s2: 3.62, accel_min_m_s2: -1.386,
    trim_alpha_deg: 1.303, drag_rise: 0.1079}
  - {speed_m_s: 220.0, trim_throttle: 0.5803, accel_max_m_s2: 3.477, accel_min_m_s2: -1.588,
    trim_alpha_deg: 0.842, drag_rise: 0.0803}
  - {speed_m_s: 240.0, trim_throttle: 0.6138, accel_max_m_s2: 3.251, accel_min_m_s2: -1.804,
    trim_alpha_deg: 0.49, drag_rise: 0.0612}
  - {speed_m_s: 260.0, trim_throttle: 0.6476, accel_max_m_s2: 2.582, accel_min_m_s2: -2.041,
    trim_alpha_deg: 0.216, drag_rise: 0.0475}
  - {speed_m_s: 280.0, trim_throttle: 0.7473, accel_max_m_s2: 1.864, accel_min_m_s2: -2.277,
    trim_alpha_deg: -0.002, drag_rise: 0.0309}
  - {speed_m_s: 300.0, trim_throttle: 0.8589, accel_max_m_s2: 1.062, accel_min_m_s2: -2.846,
    trim_alpha_deg: -0.18, drag_rise: 0.0101}
  - {speed_m_s: 320.0, trim_throttle: 0.9707, accel_max_m_s2: 0.224, accel_min_m_s2: -3.486,
    trim_alpha_deg: -0.325, drag_rise: 0.0043}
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
  - {speed_m_s: 120.0, trim_throttle: 0.4374, accel_max_m_s2: 3.292, accel_min_m_s2: -0.705,
    trim_alpha_deg: 7.289, drag_rise: 0.4712}
  - {speed_m_s: 140.0, trim_throttle: 0.4563, accel_max_m_s2: 3.289, accel_min_m_s2: -0.782,
    trim_alpha_deg: 5.013, drag_rise: 0.3494}
  - {speed_m_s: 160.0, trim_throttle: 0.4881, accel_max_m_s2: 3.208, accel_min_m_s2: -0.91,
    trim_alpha_deg: 3.527, drag_rise: 0.255}
  - {speed_m_s: 180.0, trim_throttle: 0.5266, accel_max_m_s2: 3.139, accel_min_m_s2: -1.077,
    trim_alpha_deg: 2.506, drag_rise: 0.1863}
  - {speed_m_s: 200.0, trim_throttle: 0.5603, accel_max_m_s2: 3.069, accel_min_m_s2: -1.271,
    trim_alpha_deg: 1.774, drag_rise: 0.1376}
  - {speed_m_s: 220.0, trim_throttle: 0.5893, accel_max_m_s2: 2.97, accel_min_m_s2: -1.434,
    trim_alpha_deg: 1.231, drag_rise: 0.1032}
  - {speed_m_s: 240.0, trim_throttle: 0.6201, accel_max_m_s2: 2.774, accel_min_m_s2: -1.618,
    trim_alpha_deg: 0.818, drag_rise: 0.0789}
  - {speed_m_s: 260.0, trim_throttle: 0.6639, accel_max_m_s2: 2.214, accel_min_m_s2: -1.82,
    trim_alpha_deg: 0.496, drag_rise: 0.059}
  - {speed_m_s: 280.0, trim_throttle: 0.7656, accel_max_m_s2: 1.595, accel_min_m_s2: -2.124,
    trim_alpha_deg: 0.239, drag_rise: 0.0383}
  - {speed_m_s: 300.0, trim_throttle: 0.8696, accel_max_m_s2: 0.906, accel_min_m_s2: -2.671,
    trim_alpha_deg: 0.032, drag_rise: 0.026}
  - {speed_m_s: 320.0, trim_throttle: 0.9785, accel_max_m_s2: 0.156, accel_min_m_s2: -3.276,
    trim_alpha_deg: -0.139, drag_rise: 0.0114}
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
  - {speed_m_s: 120.0, trim_throttle: 0.4477, accel_max_m_s2: 2.729, accel_min_m_s2: -0.629,
    trim_alpha_deg: 8.865, drag_rise: 0.5374}
  - {speed_m_s: 140.0, trim_throttle: 0.4575, accel_max_m_s2: 2.767, accel_min_m_s2: -0.67,
    trim_alpha_deg: 6.181, drag_rise: 0.4147}
  - {speed_m_s: 160.0, trim_throttle: 0.4865, accel_max_m_s2: 2.723, accel_min_m_s2: -0.775,
    trim_alpha_deg: 4.426, drag_rise: 0.3125}
  - {speed_m_s: 180.0, trim_throttle: 0.5247, accel_max_m_s2: 2.701, accel_min_m_s2: -0.919,
    trim_alpha_deg: 3.218, drag_rise: 0.2337}
  - {speed_m_s: 200.0, trim_throttle: 0.55, accel_max_m_s2: 2.677, accel_min_m_s2: -1.069,
    trim_alpha_deg: 2.352, drag_rise: 0.1754}
  - {speed_m_s: 220.0, trim_throttle: 0.5724, accel_max_m_s2: 2.623, accel_min_m_s2: -1.18,
    trim_alpha_deg: 1.71, drag_rise: 0.1331}
  - {speed_m_s: 240.0, trim_throttle: 0.5983, accel_max_m_s2: 2.42, accel_min_m_s2: -1.312,
    trim_alpha_deg: 1.221, drag_rise: 0.1023}
  - {speed_m_s: 260.0, trim_throttle: 0.6635, accel_max_m_s2: 1.935, accel_min_m_s2: -1.457,
    trim_alpha_deg: 0.839, drag_rise: 0.0729}
  - {speed_m_s: 280.0, trim_throttle: 0.772, accel_max_m_s2: 1.385, accel_min_m_s2: -1.896,
    trim_alpha_deg: 0.535, drag_rise: 0.0478}
  - {speed_m_s: 300.0, trim_throttle: 0.8789, accel_max_m_s2: 0.771, accel_min_m_s2: -2.436,
    trim_alpha_deg: 0.29, drag_rise: 0.0326}
  - {speed_m_s: 320.0, trim_throttle: 0.9809, accel_max_m_s2: 0.13, accel_min_m_s2: -3.019,
    trim_alpha_deg: 0.089, drag_rise: 0.023}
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
  - {speed_m_s: 140.0, trim_throttle: 0.4663, accel_max_m_s2: 2.247, accel_min_m_s2: -0.577,
    trim_alpha_deg: 7.622, drag_rise: 0.4843}
  - {speed_m_s: 160.0, trim_throttle: 0.4902, accel_max_m_s2: 2.236, accel_min_m_s2: -0.656,
    trim_alpha_deg: 5.537, drag_rise: 0.3781}
  - {speed_m_s: 180.0, trim_throttle: 0.5274, accel_max_m_s2: 2.263, accel_min_m_s2: -0.778,
    trim_alpha_deg: 4.099, drag_rise: 0.2908}
  - {speed_m_s: 200.0, trim_throttle: 0.5363, accel_max_m_s2: 2.29, accel_min_m_s2: -0.864,
    trim_alpha_deg: 3.067, drag_rise: 0.2228}
  - {speed_m_s: 220.0, trim_throttle: 0.5486, accel_max_m_s2: 2.284, accel_min_m_s2: -0.921,
    trim_alpha_deg: 2.302, drag_rise: 0.1715}
  - {speed_m_s: 240.0, trim_throttle: 0.5667, accel_max_m_s2: 2.067, accel_min_m_s2: -1.0,
    trim_alpha_deg: 1.719, drag_rise: 0.1332}
  - {speed_m_s: 260.0, trim_throttle: 0.6671, accel_max_m_s2: 1.635, accel_min_m_s2: -1.203,
    trim_alpha_deg: 1.263, drag_rise: 0.0912}
  - {speed_m_s: 280.0, trim_throttle: 0.7861, accel_max_m_s2: 1.139, accel_min_m_s2: -1.692,
    trim_alpha_deg: 0.901, drag_rise: 0.0605}
  - {speed_m_s: 300.0, trim_throttle: 0.898, accel_max_m_s2: 0.585, accel_min_m_s2: -2.228,
    trim_alpha_deg: 0.609, drag_rise: 0.0416}
  - {speed_m_s: 320.0, trim_throttle: 0.9957, accel_max_m_s2: 0.027, accel_min_m_s2: -2.813,
    trim_alpha_deg: 0.37, drag_rise: 0.0294}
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
  - {speed_m_s: 140.0, trim_throttle: 0.4769, accel_max_m_s2: 1.817, accel_min_m_s2: -0.502,
    trim_alpha_deg: 9.41, drag_rise: 0.5551}
  - {speed_m_s: 160.0, trim_throttle: 0.4832, accel_max_m_s2: 1.853, accel_min_m_s2: -0.531,
    trim_alpha_deg: 6.919, drag_rise: 0.4498}
  - {speed_m_s: 180.0, trim_throttle: 0.507, accel_max_m_s2: 1.921, accel_min_m_s2: -0.608,
    trim_alpha_deg: 5.197, drag_rise: 0.3571}
  - {speed_m_s: 200.0, trim_throttle: 0.5018, accel_max_m_s2: 1.978, accel_min_m_s2: -0.628,
    trim_alpha_deg: 3.96, drag_rise: 0.2807}
  - {speed_m_s: 220.0, trim_throttle: 0.508, accel_max_m_s2: 2.0, accel_min_m_s2: -0.658,
    trim_alpha_deg: 3.041, drag_rise: 0.2202}
  - {speed_m_s: 240.0, trim_throttle: 0.5273, accel_max_m_s2: 1.774, accel_min_m_s2: -0.709,
    trim_alpha_deg: 2.342, drag_rise: 0.1734}
  - {speed_m_s: 260.0, trim_throttle: 0.6624, accel_max_m_s2: 1.402, accel_min_m_s2: -1.017,
    trim_alpha_deg: 1.793, drag_rise: 0.115}
  - {speed_m_s: 280.0, trim_throttle: 0.7874, accel_max_m_s2: 0.966, accel_min_m_s2: -1.463,
    trim_alpha_deg: 1.358, drag_rise: 0.0775}
  - {speed_m_s: 300.0, trim_throttle: 0.9018, accel_max_m_s2: 0.497, accel_min_m_s2: -1.956,
    trim_alpha_deg: 1.007, drag_rise: 0.0536}
  - {speed_m_s: 320.0, trim_throttle: 0.9996, accel_max_m_s2: 0.002, accel_min_m_s2: -2.496,
    trim_alpha_deg: 0.72, drag_rise: 0.0381}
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
  - {speed_m_s: 160.0, trim_throttle: 0.4809, accel_max_m_s2: 1.465, accel_min_m_s2: -0.42,
    trim_alpha_deg: 8.927, drag_rise: 0.5354}
  - {speed_m_s: 180.0, trim_throttle: 0.4789, accel_max_m_s2: 1.564, accel_min_m_s2: -0.441,
    trim_alpha_deg: 6.796, drag_rise: 0.4421}
  - {speed_m_s: 200.0, trim_throttle: 0.4567, accel_max_m_s2: 1.648, accel_min_m_s2: -0.414,
    trim_alpha_deg: 5.261, drag_rise: 0.3593}
  - {speed_m_s: 220.0, trim_throttle: 0.4518, accel_max_m_s2: 1.696, accel_min_m_s2: -0.415,
    trim_alpha_deg: 4.121, drag_rise: 0.2896}
  - {speed_m_s: 240.0, trim_throttle: 0.4761, accel_max_m_s2: 1.531, accel_min_m_s2: -0.443,
    trim_alpha_deg: 3.251, drag_rise: 0.231}
  - {speed_m_s: 260.0, trim_throttle: 0.6281, accel_max_m_s2: 1.231, accel_min_m_s2: -0.754,
    trim_alpha_deg: 2.568, drag_rise: 0.1567}
  - {speed_m_s: 280.0, trim_throttle: 0.7625, accel_max_m_s2: 0.87, accel_min_m_s2: -1.137,
    trim_alpha_deg: 2.026, drag_rise: 0.1077}
  - {speed_m_s: 300.0, trim_throttle: 0.8819, accel_max_m_s2: 0.485, accel_min_m_s2: -1.566,
    trim_alpha_deg: 1.589, drag_rise: 0.0754}
  - {speed_m_s: 320.0, trim_throttle: 0.9843, accel_max_m_s2: 0.069, accel_min_m_s2: -2.017,
    trim_alpha_deg: 1.232, drag_rise: 0.054}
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
