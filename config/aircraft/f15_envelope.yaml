# The JSBSim f15's envelope, measured by `formation envelope --model f15`
# (tools/dev/envelope.py): level 1-g trims with alpha <= 10.0 deg; accelerations from
# 8.0 s at full power / idle with the surfaces held, the last 3.0 s averaged.
# docs/turns.md, "Envelope".
aircraft: f15
alpha_max_deg: 10.0
altitudes:
- alt_m: 500.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 100.0, trim_throttle: 0.2076, accel_max_m_s2: 12.964, accel_min_m_s2: -1.212,
    trim_alpha_deg: 6.854}
  - {speed_m_s: 120.0, trim_throttle: 0.2215, accel_max_m_s2: 13.151, accel_min_m_s2: -1.407,
    trim_alpha_deg: 4.635}
  - {speed_m_s: 140.0, trim_throttle: 0.2365, accel_max_m_s2: 13.326, accel_min_m_s2: -1.617,
    trim_alpha_deg: 3.179}
  - {speed_m_s: 160.0, trim_throttle: 0.2534, accel_max_m_s2: 13.49, accel_min_m_s2: -1.887,
    trim_alpha_deg: 2.168}
  - {speed_m_s: 180.0, trim_throttle: 0.2695, accel_max_m_s2: 13.528, accel_min_m_s2: -2.222,
    trim_alpha_deg: 1.551}
  - {speed_m_s: 200.0, trim_throttle: 0.2846, accel_max_m_s2: 13.534, accel_min_m_s2: -2.57,
    trim_alpha_deg: 1.159}
  - {speed_m_s: 220.0, trim_throttle: 0.3003, accel_max_m_s2: 13.583, accel_min_m_s2: -2.912,
    trim_alpha_deg: 0.867}
  - {speed_m_s: 240.0, trim_throttle: 0.3143, accel_max_m_s2: 13.623, accel_min_m_s2: -3.33,
    trim_alpha_deg: 0.644}
  - {speed_m_s: 260.0, trim_throttle: 0.3267, accel_max_m_s2: 13.669, accel_min_m_s2: -3.783,
    trim_alpha_deg: 0.471}
  - {speed_m_s: 280.0, trim_throttle: 0.3352, accel_max_m_s2: 13.747, accel_min_m_s2: -4.248,
    trim_alpha_deg: 0.333}
  - {speed_m_s: 300.0, trim_throttle: 0.3404, accel_max_m_s2: 13.827, accel_min_m_s2: -4.744,
    trim_alpha_deg: 0.224}
  - {speed_m_s: 320.0, trim_throttle: 0.3454, accel_max_m_s2: 13.915, accel_min_m_s2: -5.147,
    trim_alpha_deg: 0.137}
  - {speed_m_s: 340.0, trim_throttle: 0.35, accel_max_m_s2: 14.046, accel_min_m_s2: -5.585,
    trim_alpha_deg: 0.067}
  - {speed_m_s: 360.0, trim_throttle: 0.3522, accel_max_m_s2: 14.203, accel_min_m_s2: -6.046,
    trim_alpha_deg: 0.014}
  - {speed_m_s: 380.0, trim_throttle: 0.3558, accel_max_m_s2: 14.341, accel_min_m_s2: -6.507,
    trim_alpha_deg: -0.023}
  - {speed_m_s: 400.0, trim_throttle: 0.3595, accel_max_m_s2: 14.4, accel_min_m_s2: -6.878,
    trim_alpha_deg: -0.044}
  - {speed_m_s: 420.0, trim_throttle: 0.3625, accel_max_m_s2: 14.37, accel_min_m_s2: -7.193,
    trim_alpha_deg: -0.052}
- alt_m: 1500.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 100.0, trim_throttle: 0.2183, accel_max_m_s2: 12.04, accel_min_m_s2: -1.235,
    trim_alpha_deg: 7.607}
  - {speed_m_s: 120.0, trim_throttle: 0.231, accel_max_m_s2: 12.235, accel_min_m_s2: -1.412,
    trim_alpha_deg: 5.151}
  - {speed_m_s: 140.0, trim_throttle: 0.2456, accel_max_m_s2: 12.402, accel_min_m_s2: -1.607,
    trim_alpha_deg: 3.626}
  - {speed_m_s: 160.0, trim_throttle: 0.2614, accel_max_m_s2: 12.583, accel_min_m_s2: -1.861,
    trim_alpha_deg: 2.507}
  - {speed_m_s: 180.0, trim_throttle: 0.2767, accel_max_m_s2: 12.629, accel_min_m_s2: -2.175,
    trim_alpha_deg: 1.841}
  - {speed_m_s: 200.0, trim_throttle: 0.2912, accel_max_m_s2: 12.645, accel_min_m_s2: -2.494,
    trim_alpha_deg: 1.41}
  - {speed_m_s: 220.0, trim_throttle: 0.3066, accel_max_m_s2: 12.708, accel_min_m_s2: -2.811,
    trim_alpha_deg: 1.089}
  - {speed_m_s: 240.0, trim_throttle: 0.3202, accel_max_m_s2: 12.763, accel_min_m_s2: -3.217,
    trim_alpha_deg: 0.844}
  - {speed_m_s: 260.0, trim_throttle: 0.3322, accel_max_m_s2: 12.821, accel_min_m_s2: -3.641,
    trim_alpha_deg: 0.655}
  - {speed_m_s: 280.0, trim_throttle: 0.3385, accel_max_m_s2: 12.91, accel_min_m_s2: -4.08,
    trim_alpha_deg: 0.506}
  - {speed_m_s: 300.0, trim_throttle: 0.3419, accel_max_m_s2: 13.002, accel_min_m_s2: -4.541,
    trim_alpha_deg: 0.389}
  - {speed_m_s: 320.0, trim_throttle: 0.3454, accel_max_m_s2: 13.1, accel_min_m_s2: -4.824,
    trim_alpha_deg: 0.297}
  - {speed_m_s: 340.0, trim_throttle: 0.3485, accel_max_m_s2: 13.241, accel_min_m_s2: -5.094,
    trim_alpha_deg: 0.225}
  - {speed_m_s: 360.0, trim_throttle: 0.3508, accel_max_m_s2: 13.406, accel_min_m_s2: -5.378,
    trim_alpha_deg: 0.173}
  - {speed_m_s: 380.0, trim_throttle: 0.3533, accel_max_m_s2: 13.556, accel_min_m_s2: -5.663,
    trim_alpha_deg: 0.138}
  - {speed_m_s: 400.0, trim_throttle: 0.356, accel_max_m_s2: 13.616, accel_min_m_s2: -5.944,
    trim_alpha_deg: 0.121}
  - {speed_m_s: 420.0, trim_throttle: 0.3589, accel_max_m_s2: 13.575, accel_min_m_s2: -6.226,
    trim_alpha_deg: 0.126}
- alt_m: 3000.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 100.0, trim_throttle: 0.2662, accel_max_m_s2: 9.811, accel_min_m_s2: -1.52,
    trim_alpha_deg: 9.266}
  - {speed_m_s: 120.0, trim_throttle: 0.2485, accel_max_m_s2: 10.861, accel_min_m_s2: -1.42,
    trim_alpha_deg: 6.058}
  - {speed_m_s: 140.0, trim_throttle: 0.2619, accel_max_m_s2: 11.012, accel_min_m_s2: -1.59,
    trim_alpha_deg: 4.347}
  - {speed_m_s: 160.0, trim_throttle: 0.2761, accel_max_m_s2: 11.211, accel_min_m_s2: -1.821,
    trim_alpha_deg: 3.102}
  - {speed_m_s: 180.0, trim_throttle: 0.2901, accel_max_m_s2: 11.262, accel_min_m_s2: -2.102,
    trim_alpha_deg: 2.356}
  - {speed_m_s: 200.0, trim_throttle: 0.3038, accel_max_m_s2: 11.287, accel_min_m_s2: -2.376,
    trim_alpha_deg: 1.855}
  - {speed_m_s: 220.0, trim_throttle: 0.3182, accel_max_m_s2: 11.363, accel_min_m_s2: -2.668,
    trim_alpha_deg: 1.483}
  - {speed_m_s: 240.0, trim_throttle: 0.3309, accel_max_m_s2: 11.434, accel_min_m_s2: -3.037,
    trim_alpha_deg: 1.201}
  - {speed_m_s: 260.0, trim_throttle: 0.3424, accel_max_m_s2: 11.504, accel_min_m_s2: -3.415,
    trim_alpha_deg: 0.984}
  - {speed_m_s: 280.0, trim_throttle: 0.343, accel_max_m_s2: 11.602, accel_min_m_s2: -3.823,
    trim_alpha_deg: 0.816}
  - {speed_m_s: 300.0, trim_throttle: 0.3425, accel_max_m_s2: 11.702, accel_min_m_s2: -4.115,
    trim_alpha_deg: 0.686}
  - {speed_m_s: 320.0, trim_throttle: 0.3426, accel_max_m_s2: 11.806, accel_min_m_s2: -4.223,
    trim_alpha_deg: 0.586}
  - {speed_m_s: 340.0, trim_throttle: 0.3441, accel_max_m_s2: 11.952, accel_min_m_s2: -4.341,
    trim_alpha_deg: 0.513}
  - {speed_m_s: 360.0, trim_throttle: 0.3466, accel_max_m_s2: 12.118, accel_min_m_s2: -4.474,
    trim_alpha_deg: 0.465}
  - {speed_m_s: 380.0, trim_throttle: 0.3494, accel_max_m_s2: 12.269, accel_min_m_s2: -4.704,
    trim_alpha_deg: 0.442}
  - {speed_m_s: 400.0, trim_throttle: 0.3525, accel_max_m_s2: 12.31, accel_min_m_s2: -4.961,
    trim_alpha_deg: 0.446}
  - {speed_m_s: 420.0, trim_throttle: 0.3559, accel_max_m_s2: 12.228, accel_min_m_s2: -5.246,
    trim_alpha_deg: 0.487}
- alt_m: 4500.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 100.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 120.0, trim_throttle: 0.2572, accel_max_m_s2: 9.653, accel_min_m_s2: -1.313,
    trim_alpha_deg: 7.16}
  - {speed_m_s: 140.0, trim_throttle: 0.2708, accel_max_m_s2: 9.821, accel_min_m_s2: -1.468,
    trim_alpha_deg: 5.148}
  - {speed_m_s: 160.0, trim_throttle: 0.2856, accel_max_m_s2: 10.013, accel_min_m_s2: -1.694,
    trim_alpha_deg: 3.825}
  - {speed_m_s: 180.0, trim_throttle: 0.2999, accel_max_m_s2: 10.077, accel_min_m_s2: -1.957,
    trim_alpha_deg: 2.989}
  - {speed_m_s: 200.0, trim_throttle: 0.3142, accel_max_m_s2: 10.116, accel_min_m_s2: -2.211,
    trim_alpha_deg: 2.403}
  - {speed_m_s: 220.0, trim_throttle: 0.3287, accel_max_m_s2: 10.203, accel_min_m_s2: -2.505,
    trim_alpha_deg: 1.97}
  - {speed_m_s: 240.0, trim_throttle: 0.3416, accel_max_m_s2: 10.287, accel_min_m_s2: -2.848,
    trim_alpha_deg: 1.643}
  - {speed_m_s: 260.0, trim_throttle: 0.3518, accel_max_m_s2: 10.367, accel_min_m_s2: -3.201,
    trim_alpha_deg: 1.394}
  - {speed_m_s: 280.0, trim_throttle: 0.3489, accel_max_m_s2: 10.474, accel_min_m_s2: -3.595,
    trim_alpha_deg: 1.203}
  - {speed_m_s: 300.0, trim_throttle: 0.3467, accel_max_m_s2: 10.581, accel_min_m_s2: -3.704,
    trim_alpha_deg: 1.059}
  - {speed_m_s: 320.0, trim_throttle: 0.3453, accel_max_m_s2: 10.691, accel_min_m_s2: -3.763,
    trim_alpha_deg: 0.953}
  - {speed_m_s: 340.0, trim_throttle: 0.3469, accel_max_m_s2: 10.842, accel_min_m_s2: -3.831,
    trim_alpha_deg: 0.881}
  - {speed_m_s: 360.0, trim_throttle: 0.3492, accel_max_m_s2: 11.007, accel_min_m_s2: -3.978,
    trim_alpha_deg: 0.842}
  - {speed_m_s: 380.0, trim_throttle: 0.352, accel_max_m_s2: 11.15, accel_min_m_s2: -4.207,
    trim_alpha_deg: 0.84}
  - {speed_m_s: 400.0, trim_throttle: 0.3552, accel_max_m_s2: 11.154, accel_min_m_s2: -4.461,
    trim_alpha_deg: 0.881}
  - {speed_m_s: 420.0, trim_throttle: 0.3593, accel_max_m_s2: 11.012, accel_min_m_s2: -4.756,
    trim_alpha_deg: 0.985}
- alt_m: 6000.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 100.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 120.0, trim_throttle: 0.2887, accel_max_m_s2: 7.926, accel_min_m_s2: -1.345,
    trim_alpha_deg: 8.693}
  - {speed_m_s: 140.0, trim_throttle: 0.2823, accel_max_m_s2: 8.623, accel_min_m_s2: -1.352,
    trim_alpha_deg: 6.129}
  - {speed_m_s: 160.0, trim_throttle: 0.2975, accel_max_m_s2: 8.799, accel_min_m_s2: -1.563,
    trim_alpha_deg: 4.625}
  - {speed_m_s: 180.0, trim_throttle: 0.3128, accel_max_m_s2: 8.863, accel_min_m_s2: -1.814,
    trim_alpha_deg: 3.775}
  - {speed_m_s: 200.0, trim_throttle: 0.3279, accel_max_m_s2: 8.92, accel_min_m_s2: -2.048,
    trim_alpha_deg: 3.085}
  - {speed_m_s: 220.0, trim_throttle: 0.3426, accel_max_m_s2: 9.012, accel_min_m_s2: -2.342,
    trim_alpha_deg: 2.577}
  - {speed_m_s: 240.0, trim_throttle: 0.3557, accel_max_m_s2: 9.102, accel_min_m_s2: -2.663,
    trim_alpha_deg: 2.196}
  - {speed_m_s: 260.0, trim_throttle: 0.3617, accel_max_m_s2: 9.187, accel_min_m_s2: -2.996,
    trim_alpha_deg: 1.909}
  - {speed_m_s: 280.0, trim_throttle: 0.3566, accel_max_m_s2: 9.293, accel_min_m_s2: -3.287,
    trim_alpha_deg: 1.692}
  - {speed_m_s: 300.0, trim_throttle: 0.3525, accel_max_m_s2: 9.4, accel_min_m_s2: -3.291,
    trim_alpha_deg: 1.533}
  - {speed_m_s: 320.0, trim_throttle: 0.35, accel_max_m_s2: 9.506, accel_min_m_s2: -3.306,
    trim_alpha_deg: 1.422}
  - {speed_m_s: 340.0, trim_throttle: 0.3516, accel_max_m_s2: 9.651, accel_min_m_s2: -3.343,
    trim_alpha_deg: 1.357}
  - {speed_m_s: 360.0, trim_throttle: 0.3539, accel_max_m_s2: 9.804, accel_min_m_s2: -3.535,
    trim_alpha_deg: 1.337}
  - {speed_m_s: 380.0, trim_throttle: 0.357, accel_max_m_s2: 9.927, accel_min_m_s2: -3.759,
    trim_alpha_deg: 1.372}
  - {speed_m_s: 400.0, trim_throttle: 0.3607, accel_max_m_s2: 9.873, accel_min_m_s2: -4.021,
    trim_alpha_deg: 1.478}
  - {speed_m_s: 420.0, trim_throttle: 0.3664, accel_max_m_s2: 9.635, accel_min_m_s2: -4.345,
    trim_alpha_deg: 1.697}
- alt_m: 7500.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 100.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 120.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 140.0, trim_throttle: 0.2887, accel_max_m_s2: 7.578, accel_min_m_s2: -1.207,
    trim_alpha_deg: 7.34}
  - {speed_m_s: 160.0, trim_throttle: 0.3032, accel_max_m_s2: 7.746, accel_min_m_s2: -1.393,
    trim_alpha_deg: 5.603}
  - {speed_m_s: 180.0, trim_throttle: 0.3186, accel_max_m_s2: 7.802, accel_min_m_s2: -1.607,
    trim_alpha_deg: 4.637}
  - {speed_m_s: 200.0, trim_throttle: 0.3302, accel_max_m_s2: 7.851, accel_min_m_s2: -1.822,
    trim_alpha_deg: 3.941}
  - {speed_m_s: 220.0, trim_throttle: 0.3394, accel_max_m_s2: 7.969, accel_min_m_s2: -2.016,
    trim_alpha_deg: 3.342}
  - {speed_m_s: 240.0, trim_throttle: 0.3483, accel_max_m_s2: 8.063, accel_min_m_s2: -2.22,
    trim_alpha_deg: 2.896}
  - {speed_m_s: 260.0, trim_throttle: 0.3529, accel_max_m_s2: 8.151, accel_min_m_s2: -2.436,
    trim_alpha_deg: 2.564}
  - {speed_m_s: 280.0, trim_throttle: 0.3551, accel_max_m_s2: 8.258, accel_min_m_s2: -2.602,
    trim_alpha_deg: 2.318}
  - {speed_m_s: 300.0, trim_throttle: 0.3579, accel_max_m_s2: 8.361, accel_min_m_s2: -2.756,
    trim_alpha_deg: 2.144}
  - {speed_m_s: 320.0, trim_throttle: 0.3599, accel_max_m_s2: 8.464, accel_min_m_s2: -2.924,
    trim_alpha_deg: 2.033}
  - {speed_m_s: 340.0, trim_throttle: 0.3615, accel_max_m_s2: 8.598, accel_min_m_s2: -3.105,
    trim_alpha_deg: 1.983}
  - {speed_m_s: 360.0, trim_throttle: 0.3641, accel_max_m_s2: 8.732, accel_min_m_s2: -3.303,
    trim_alpha_deg: 2.0}
  - {speed_m_s: 380.0, trim_throttle: 0.3677, accel_max_m_s2: 8.818, accel_min_m_s2: -3.533,
    trim_alpha_deg: 2.101}
  - {speed_m_s: 400.0, trim_throttle: 0.3728, accel_max_m_s2: 8.673, accel_min_m_s2: -3.82,
    trim_alpha_deg: 2.326}
  - {speed_m_s: 420.0, trim_throttle: 0.382, accel_max_m_s2: 8.279, accel_min_m_s2: -4.216,
    trim_alpha_deg: 2.775}
- alt_m: 9000.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 100.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 120.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 140.0, trim_throttle: 0.337, accel_max_m_s2: 5.841, accel_min_m_s2: -1.298,
    trim_alpha_deg: 9.154}
  - {speed_m_s: 160.0, trim_throttle: 0.3101, accel_max_m_s2: 6.684, accel_min_m_s2: -1.219,
    trim_alpha_deg: 6.834}
  - {speed_m_s: 180.0, trim_throttle: 0.325, accel_max_m_s2: 6.748, accel_min_m_s2: -1.391,
    trim_alpha_deg: 5.677}
  - {speed_m_s: 200.0, trim_throttle: 0.3259, accel_max_m_s2: 6.796, accel_min_m_s2: -1.524,
    trim_alpha_deg: 4.858}
  - {speed_m_s: 220.0, trim_throttle: 0.3259, accel_max_m_s2: 6.882, accel_min_m_s2: -1.579,
    trim_alpha_deg: 4.265}
  - {speed_m_s: 240.0, trim_throttle: 0.3266, accel_max_m_s2: 6.988, accel_min_m_s2: -1.643,
    trim_alpha_deg: 3.794}
  - {speed_m_s: 260.0, trim_throttle: 0.3422, accel_max_m_s2: 7.084, accel_min_m_s2: -1.762,
    trim_alpha_deg: 3.407}
  - {speed_m_s: 280.0, trim_throttle: 0.3582, accel_max_m_s2: 7.184, accel_min_m_s2: -2.065,
    trim_alpha_deg: 3.13}
  - {speed_m_s: 300.0, trim_throttle: 0.3723, accel_max_m_s2: 7.277, accel_min_m_s2: -2.38,
    trim_alpha_deg: 2.943}
  - {speed_m_s: 320.0, trim_throttle: 0.3755, accel_max_m_s2: 7.366, accel_min_m_s2: -2.72,
    trim_alpha_deg: 2.841}
  - {speed_m_s: 340.0, trim_throttle: 0.3774, accel_max_m_s2: 7.479, accel_min_m_s2: -2.922,
    trim_alpha_deg: 2.825}
  - {speed_m_s: 360.0, trim_throttle: 0.3808, accel_max_m_s2: 7.578, accel_min_m_s2: -3.126,
    trim_alpha_deg: 2.911}
  - {speed_m_s: 380.0, trim_throttle: 0.3855, accel_max_m_s2: 7.602, accel_min_m_s2: -3.379,
    trim_alpha_deg: 3.137}
  - {speed_m_s: 400.0, trim_throttle: 0.394, accel_max_m_s2: 7.314, accel_min_m_s2: -3.726,
    trim_alpha_deg: 3.599}
  - {speed_m_s: 420.0, trim_throttle: 0.4099, accel_max_m_s2: 6.635, accel_min_m_s2: -4.223,
    trim_alpha_deg: 4.361}
- alt_m: 10500.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 100.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 120.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 140.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 160.0, trim_throttle: 0.3397, accel_max_m_s2: 5.07, accel_min_m_s2: -1.161,
    trim_alpha_deg: 8.548}
  - {speed_m_s: 180.0, trim_throttle: 0.3301, accel_max_m_s2: 5.532, accel_min_m_s2: -1.196,
    trim_alpha_deg: 7.004}
  - {speed_m_s: 200.0, trim_throttle: 0.3272, accel_max_m_s2: 5.58, accel_min_m_s2: -1.266,
    trim_alpha_deg: 6.016}
  - {speed_m_s: 220.0, trim_throttle: 0.3257, accel_max_m_s2: 5.656, accel_min_m_s2: -1.299,
    trim_alpha_deg: 5.303}
  - {speed_m_s: 240.0, trim_throttle: 0.3276, accel_max_m_s2: 5.733, accel_min_m_s2: -1.34,
    trim_alpha_deg: 4.787}
  - {speed_m_s: 260.0, trim_throttle: 0.3475, accel_max_m_s2: 5.801, accel_min_m_s2: -1.522,
    trim_alpha_deg: 4.417}
  - {speed_m_s: 280.0, trim_throttle: 0.3648, accel_max_m_s2: 5.879, accel_min_m_s2: -1.794,
    trim_alpha_deg: 4.163}
  - {speed_m_s: 300.0, trim_throttle: 0.3784, accel_max_m_s2: 5.95, accel_min_m_s2: -2.086,
    trim_alpha_deg: 4.011}
  - {speed_m_s: 320.0, trim_throttle: 0.3806, accel_max_m_s2: 6.019, accel_min_m_s2: -2.343,
    trim_alpha_deg: 3.936}
  - {speed_m_s: 340.0, trim_throttle: 0.3846, accel_max_m_s2: 6.082, accel_min_m_s2: -2.521,
    trim_alpha_deg: 3.989}
  - {speed_m_s: 360.0, trim_throttle: 0.3907, accel_max_m_s2: 6.115, accel_min_m_s2: -2.727,
    trim_alpha_deg: 4.156}
  - {speed_m_s: 380.0, trim_throttle: 0.3991, accel_max_m_s2: 6.05, accel_min_m_s2: -3.01,
    trim_alpha_deg: 4.484}
  - {speed_m_s: 400.0, trim_throttle: 0.4141, accel_max_m_s2: 5.608, accel_min_m_s2: -3.418,
    trim_alpha_deg: 5.086}
  - {speed_m_s: 420.0, trim_throttle: 0.4362, accel_max_m_s2: 4.952, accel_min_m_s2: -3.913,
    trim_alpha_deg: 5.846}
- alt_m: 12000.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 100.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 120.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 140.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 160.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null}
  - {speed_m_s: 180.0, trim_throttle: 0.392, accel_max_m_s2: 3.715, accel_min_m_s2: -1.271,
    trim_alpha_deg: 9.228}
  - {speed_m_s: 200.0, trim_throttle: 0.3327, accel_max_m_s2: 4.347, accel_min_m_s2: -1.03,
    trim_alpha_deg: 7.653}
  - {speed_m_s: 220.0, trim_throttle: 0.3309, accel_max_m_s2: 4.4, accel_min_m_s2: -1.058,
    trim_alpha_deg: 6.761}
  - {speed_m_s: 240.0, trim_throttle: 0.3343, accel_max_m_s2: 4.461, accel_min_m_s2: -1.094,
    trim_alpha_deg: 6.116}
  - {speed_m_s: 260.0, trim_throttle: 0.3519, accel_max_m_s2: 4.509, accel_min_m_s2: -1.263,
    trim_alpha_deg: 5.656}
  - {speed_m_s: 280.0, trim_throttle: 0.3681, accel_max_m_s2: 4.559, accel_min_m_s2: -1.47,
    trim_alpha_deg: 5.345}
  - {speed_m_s: 300.0, trim_throttle: 0.3805, accel_max_m_s2: 4.602, accel_min_m_s2: -1.694,
    trim_alpha_deg: 5.163}
  - {speed_m_s: 320.0, trim_throttle: 0.3851, accel_max_m_s2: 4.624, accel_min_m_s2: -1.875,
    trim_alpha_deg: 5.105}
  - {speed_m_s: 340.0, trim_throttle: 0.392, accel_max_m_s2: 4.64, accel_min_m_s2: -2.049,
    trim_alpha_deg: 5.18}
  - {speed_m_s: 360.0, trim_throttle: 0.4018, accel_max_m_s2: 4.616, accel_min_m_s2: -2.271,
    trim_alpha_deg: 5.421}
  - {speed_m_s: 380.0, trim_throttle: 0.4159, accel_max_m_s2: 4.501, accel_min_m_s2: -2.577,
    trim_alpha_deg: 5.903}
  - {speed_m_s: 400.0, trim_throttle: 0.4405, accel_max_m_s2: 3.997, accel_min_m_s2: -3.05,
    trim_alpha_deg: 6.816}
  - {speed_m_s: 420.0, trim_throttle: 0.4678, accel_max_m_s2: 3.418, accel_min_m_s2: -3.479,
    trim_alpha_deg: 7.579}
