# The JSBSim f15's envelope, measured by `formation envelope --model f15`
# (tools/dev/envelope.py): level 1-g trims with alpha <= 10.0 deg; accelerations from
# 8.0 s at full power / idle with the surfaces held, the last 3.0 s averaged; the drag's rise with load factor at n = 1.2.
# docs/turns.md, "Envelope".
aircraft: f15
alpha_max_deg: 10.0
altitudes:
- alt_m: 500.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 100.0, trim_throttle: 0.2076, accel_max_m_s2: 12.964, accel_min_m_s2: -1.212,
    trim_alpha_deg: 6.854, drag_rise: 0.4601}
  - {speed_m_s: 120.0, trim_throttle: 0.2215, accel_max_m_s2: 13.151, accel_min_m_s2: -1.407,
    trim_alpha_deg: 4.635, drag_rise: 0.3255}
  - {speed_m_s: 140.0, trim_throttle: 0.2365, accel_max_m_s2: 13.326, accel_min_m_s2: -1.617,
    trim_alpha_deg: 3.179, drag_rise: 0.3131}
  - {speed_m_s: 160.0, trim_throttle: 0.2534, accel_max_m_s2: 13.49, accel_min_m_s2: -1.887,
    trim_alpha_deg: 2.168, drag_rise: 0.2924}
  - {speed_m_s: 180.0, trim_throttle: 0.2695, accel_max_m_s2: 13.528, accel_min_m_s2: -2.222,
    trim_alpha_deg: 1.551, drag_rise: 0.2718}
  - {speed_m_s: 200.0, trim_throttle: 0.2846, accel_max_m_s2: 13.534, accel_min_m_s2: -2.57,
    trim_alpha_deg: 1.159, drag_rise: 0.2522}
  - {speed_m_s: 220.0, trim_throttle: 0.3003, accel_max_m_s2: 13.583, accel_min_m_s2: -2.912,
    trim_alpha_deg: 0.867, drag_rise: 0.2339}
  - {speed_m_s: 240.0, trim_throttle: 0.3143, accel_max_m_s2: 13.623, accel_min_m_s2: -3.33,
    trim_alpha_deg: 0.644, drag_rise: 0.2171}
  - {speed_m_s: 260.0, trim_throttle: 0.3267, accel_max_m_s2: 13.669, accel_min_m_s2: -3.783,
    trim_alpha_deg: 0.471, drag_rise: 0.2018}
  - {speed_m_s: 280.0, trim_throttle: 0.3352, accel_max_m_s2: 13.747, accel_min_m_s2: -4.248,
    trim_alpha_deg: 0.333, drag_rise: 0.188}
  - {speed_m_s: 300.0, trim_throttle: 0.3404, accel_max_m_s2: 13.827, accel_min_m_s2: -4.744,
    trim_alpha_deg: 0.224, drag_rise: 0.1755}
  - {speed_m_s: 320.0, trim_throttle: 0.3454, accel_max_m_s2: 13.915, accel_min_m_s2: -5.147,
    trim_alpha_deg: 0.137, drag_rise: 0.1644}
  - {speed_m_s: 340.0, trim_throttle: 0.35, accel_max_m_s2: 14.046, accel_min_m_s2: -5.585,
    trim_alpha_deg: 0.067, drag_rise: 0.1544}
  - {speed_m_s: 360.0, trim_throttle: 0.3522, accel_max_m_s2: 14.203, accel_min_m_s2: -6.046,
    trim_alpha_deg: 0.014, drag_rise: 0.1456}
  - {speed_m_s: 380.0, trim_throttle: 0.3558, accel_max_m_s2: 14.341, accel_min_m_s2: -6.507,
    trim_alpha_deg: -0.023, drag_rise: 0.1146}
  - {speed_m_s: 400.0, trim_throttle: 0.3595, accel_max_m_s2: 14.4, accel_min_m_s2: -6.878,
    trim_alpha_deg: -0.044, drag_rise: 0.0896}
  - {speed_m_s: 420.0, trim_throttle: 0.3625, accel_max_m_s2: 14.37, accel_min_m_s2: -7.193,
    trim_alpha_deg: -0.052, drag_rise: 0.0811}
- alt_m: 1500.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 100.0, trim_throttle: 0.2183, accel_max_m_s2: 12.04, accel_min_m_s2: -1.235,
    trim_alpha_deg: 7.607, drag_rise: 1.0409}
  - {speed_m_s: 120.0, trim_throttle: 0.231, accel_max_m_s2: 12.235, accel_min_m_s2: -1.412,
    trim_alpha_deg: 5.151, drag_rise: 0.3285}
  - {speed_m_s: 140.0, trim_throttle: 0.2456, accel_max_m_s2: 12.402, accel_min_m_s2: -1.607,
    trim_alpha_deg: 3.626, drag_rise: 0.3131}
  - {speed_m_s: 160.0, trim_throttle: 0.2614, accel_max_m_s2: 12.583, accel_min_m_s2: -1.861,
    trim_alpha_deg: 2.507, drag_rise: 0.2981}
  - {speed_m_s: 180.0, trim_throttle: 0.2767, accel_max_m_s2: 12.629, accel_min_m_s2: -2.175,
    trim_alpha_deg: 1.841, drag_rise: 0.2787}
  - {speed_m_s: 200.0, trim_throttle: 0.2912, accel_max_m_s2: 12.645, accel_min_m_s2: -2.494,
    trim_alpha_deg: 1.41, drag_rise: 0.26}
  - {speed_m_s: 220.0, trim_throttle: 0.3066, accel_max_m_s2: 12.708, accel_min_m_s2: -2.811,
    trim_alpha_deg: 1.089, drag_rise: 0.2424}
  - {speed_m_s: 240.0, trim_throttle: 0.3202, accel_max_m_s2: 12.763, accel_min_m_s2: -3.217,
    trim_alpha_deg: 0.844, drag_rise: 0.226}
  - {speed_m_s: 260.0, trim_throttle: 0.3322, accel_max_m_s2: 12.821, accel_min_m_s2: -3.641,
    trim_alpha_deg: 0.655, drag_rise: 0.2109}
  - {speed_m_s: 280.0, trim_throttle: 0.3385, accel_max_m_s2: 12.91, accel_min_m_s2: -4.08,
    trim_alpha_deg: 0.506, drag_rise: 0.1972}
  - {speed_m_s: 300.0, trim_throttle: 0.3419, accel_max_m_s2: 13.002, accel_min_m_s2: -4.541,
    trim_alpha_deg: 0.389, drag_rise: 0.1847}
  - {speed_m_s: 320.0, trim_throttle: 0.3454, accel_max_m_s2: 13.1, accel_min_m_s2: -4.824,
    trim_alpha_deg: 0.297, drag_rise: 0.1735}
  - {speed_m_s: 340.0, trim_throttle: 0.3485, accel_max_m_s2: 13.241, accel_min_m_s2: -5.094,
    trim_alpha_deg: 0.225, drag_rise: 0.1634}
  - {speed_m_s: 360.0, trim_throttle: 0.3508, accel_max_m_s2: 13.406, accel_min_m_s2: -5.378,
    trim_alpha_deg: 0.173, drag_rise: 0.1545}
  - {speed_m_s: 380.0, trim_throttle: 0.3533, accel_max_m_s2: 13.556, accel_min_m_s2: -5.663,
    trim_alpha_deg: 0.138, drag_rise: 0.1465}
  - {speed_m_s: 400.0, trim_throttle: 0.356, accel_max_m_s2: 13.616, accel_min_m_s2: -5.944,
    trim_alpha_deg: 0.121, drag_rise: 0.1395}
  - {speed_m_s: 420.0, trim_throttle: 0.3589, accel_max_m_s2: 13.575, accel_min_m_s2: -6.226,
    trim_alpha_deg: 0.126, drag_rise: 0.1333}
- alt_m: 3000.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 100.0, trim_throttle: 0.2662, accel_max_m_s2: 9.811, accel_min_m_s2: -1.52,
    trim_alpha_deg: 9.266, drag_rise: 1.0679}
  - {speed_m_s: 120.0, trim_throttle: 0.2485, accel_max_m_s2: 10.861, accel_min_m_s2: -1.42,
    trim_alpha_deg: 6.058, drag_rise: 0.3321}
  - {speed_m_s: 140.0, trim_throttle: 0.2619, accel_max_m_s2: 11.012, accel_min_m_s2: -1.59,
    trim_alpha_deg: 4.347, drag_rise: 0.3159}
  - {speed_m_s: 160.0, trim_throttle: 0.2761, accel_max_m_s2: 11.211, accel_min_m_s2: -1.821,
    trim_alpha_deg: 3.102, drag_rise: 0.3061}
  - {speed_m_s: 180.0, trim_throttle: 0.2901, accel_max_m_s2: 11.262, accel_min_m_s2: -2.102,
    trim_alpha_deg: 2.356, drag_rise: 0.2883}
  - {speed_m_s: 200.0, trim_throttle: 0.3038, accel_max_m_s2: 11.287, accel_min_m_s2: -2.376,
    trim_alpha_deg: 1.855, drag_rise: 0.271}
  - {speed_m_s: 220.0, trim_throttle: 0.3182, accel_max_m_s2: 11.363, accel_min_m_s2: -2.668,
    trim_alpha_deg: 1.483, drag_rise: 0.2544}
  - {speed_m_s: 240.0, trim_throttle: 0.3309, accel_max_m_s2: 11.434, accel_min_m_s2: -3.037,
    trim_alpha_deg: 1.201, drag_rise: 0.2388}
  - {speed_m_s: 260.0, trim_throttle: 0.3424, accel_max_m_s2: 11.504, accel_min_m_s2: -3.415,
    trim_alpha_deg: 0.984, drag_rise: 0.2242}
  - {speed_m_s: 280.0, trim_throttle: 0.343, accel_max_m_s2: 11.602, accel_min_m_s2: -3.823,
    trim_alpha_deg: 0.816, drag_rise: 0.2107}
  - {speed_m_s: 300.0, trim_throttle: 0.3425, accel_max_m_s2: 11.702, accel_min_m_s2: -4.115,
    trim_alpha_deg: 0.686, drag_rise: 0.1984}
  - {speed_m_s: 320.0, trim_throttle: 0.3426, accel_max_m_s2: 11.806, accel_min_m_s2: -4.223,
    trim_alpha_deg: 0.586, drag_rise: 0.1871}
  - {speed_m_s: 340.0, trim_throttle: 0.3441, accel_max_m_s2: 11.952, accel_min_m_s2: -4.341,
    trim_alpha_deg: 0.513, drag_rise: 0.1768}
  - {speed_m_s: 360.0, trim_throttle: 0.3466, accel_max_m_s2: 12.118, accel_min_m_s2: -4.474,
    trim_alpha_deg: 0.465, drag_rise: 0.1676}
  - {speed_m_s: 380.0, trim_throttle: 0.3494, accel_max_m_s2: 12.269, accel_min_m_s2: -4.704,
    trim_alpha_deg: 0.442, drag_rise: 0.1592}
  - {speed_m_s: 400.0, trim_throttle: 0.3525, accel_max_m_s2: 12.31, accel_min_m_s2: -4.961,
    trim_alpha_deg: 0.446, drag_rise: 0.1518}
  - {speed_m_s: 420.0, trim_throttle: 0.3559, accel_max_m_s2: 12.228, accel_min_m_s2: -5.246,
    trim_alpha_deg: 0.487, drag_rise: 0.1451}
- alt_m: 4500.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 100.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 120.0, trim_throttle: 0.2572, accel_max_m_s2: 9.653, accel_min_m_s2: -1.313,
    trim_alpha_deg: 7.16, drag_rise: 0.6526}
  - {speed_m_s: 140.0, trim_throttle: 0.2708, accel_max_m_s2: 9.821, accel_min_m_s2: -1.468,
    trim_alpha_deg: 5.148, drag_rise: 0.3217}
  - {speed_m_s: 160.0, trim_throttle: 0.2856, accel_max_m_s2: 10.013, accel_min_m_s2: -1.694,
    trim_alpha_deg: 3.825, drag_rise: 0.3077}
  - {speed_m_s: 180.0, trim_throttle: 0.2999, accel_max_m_s2: 10.077, accel_min_m_s2: -1.957,
    trim_alpha_deg: 2.989, drag_rise: 0.2967}
  - {speed_m_s: 200.0, trim_throttle: 0.3142, accel_max_m_s2: 10.116, accel_min_m_s2: -2.211,
    trim_alpha_deg: 2.403, drag_rise: 0.281}
  - {speed_m_s: 220.0, trim_throttle: 0.3287, accel_max_m_s2: 10.203, accel_min_m_s2: -2.505,
    trim_alpha_deg: 1.97, drag_rise: 0.2656}
  - {speed_m_s: 240.0, trim_throttle: 0.3416, accel_max_m_s2: 10.287, accel_min_m_s2: -2.848,
    trim_alpha_deg: 1.643, drag_rise: 0.2508}
  - {speed_m_s: 260.0, trim_throttle: 0.3518, accel_max_m_s2: 10.367, accel_min_m_s2: -3.201,
    trim_alpha_deg: 1.394, drag_rise: 0.2368}
  - {speed_m_s: 280.0, trim_throttle: 0.3489, accel_max_m_s2: 10.474, accel_min_m_s2: -3.595,
    trim_alpha_deg: 1.203, drag_rise: 0.2237}
  - {speed_m_s: 300.0, trim_throttle: 0.3467, accel_max_m_s2: 10.581, accel_min_m_s2: -3.704,
    trim_alpha_deg: 1.059, drag_rise: 0.2116}
  - {speed_m_s: 320.0, trim_throttle: 0.3453, accel_max_m_s2: 10.691, accel_min_m_s2: -3.763,
    trim_alpha_deg: 0.953, drag_rise: 0.2003}
  - {speed_m_s: 340.0, trim_throttle: 0.3469, accel_max_m_s2: 10.842, accel_min_m_s2: -3.831,
    trim_alpha_deg: 0.881, drag_rise: 0.1899}
  - {speed_m_s: 360.0, trim_throttle: 0.3492, accel_max_m_s2: 11.007, accel_min_m_s2: -3.978,
    trim_alpha_deg: 0.842, drag_rise: 0.1804}
  - {speed_m_s: 380.0, trim_throttle: 0.352, accel_max_m_s2: 11.15, accel_min_m_s2: -4.207,
    trim_alpha_deg: 0.84, drag_rise: 0.1716}
  - {speed_m_s: 400.0, trim_throttle: 0.3552, accel_max_m_s2: 11.154, accel_min_m_s2: -4.461,
    trim_alpha_deg: 0.881, drag_rise: 0.1635}
  - {speed_m_s: 420.0, trim_throttle: 0.3593, accel_max_m_s2: 11.012, accel_min_m_s2: -4.756,
    trim_alpha_deg: 0.985, drag_rise: 0.1559}
- alt_m: 6000.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 100.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 120.0, trim_throttle: 0.2887, accel_max_m_s2: 7.926, accel_min_m_s2: -1.345,
    trim_alpha_deg: 8.693, drag_rise: 1.1392}
  - {speed_m_s: 140.0, trim_throttle: 0.2823, accel_max_m_s2: 8.623, accel_min_m_s2: -1.352,
    trim_alpha_deg: 6.129, drag_rise: 0.3262}
  - {speed_m_s: 160.0, trim_throttle: 0.2975, accel_max_m_s2: 8.799, accel_min_m_s2: -1.563,
    trim_alpha_deg: 4.625, drag_rise: 0.3133}
  - {speed_m_s: 180.0, trim_throttle: 0.3128, accel_max_m_s2: 8.863, accel_min_m_s2: -1.814,
    trim_alpha_deg: 3.775, drag_rise: 0.3011}
  - {speed_m_s: 200.0, trim_throttle: 0.3279, accel_max_m_s2: 8.92, accel_min_m_s2: -2.048,
    trim_alpha_deg: 3.085, drag_rise: 0.29}
  - {speed_m_s: 220.0, trim_throttle: 0.3426, accel_max_m_s2: 9.012, accel_min_m_s2: -2.342,
    trim_alpha_deg: 2.577, drag_rise: 0.2756}
  - {speed_m_s: 240.0, trim_throttle: 0.3557, accel_max_m_s2: 9.102, accel_min_m_s2: -2.663,
    trim_alpha_deg: 2.196, drag_rise: 0.2618}
  - {speed_m_s: 260.0, trim_throttle: 0.3617, accel_max_m_s2: 9.187, accel_min_m_s2: -2.996,
    trim_alpha_deg: 1.909, drag_rise: 0.2486}
  - {speed_m_s: 280.0, trim_throttle: 0.3566, accel_max_m_s2: 9.293, accel_min_m_s2: -3.287,
    trim_alpha_deg: 1.692, drag_rise: 0.2359}
  - {speed_m_s: 300.0, trim_throttle: 0.3525, accel_max_m_s2: 9.4, accel_min_m_s2: -3.291,
    trim_alpha_deg: 1.533, drag_rise: 0.224}
  - {speed_m_s: 320.0, trim_throttle: 0.35, accel_max_m_s2: 9.506, accel_min_m_s2: -3.306,
    trim_alpha_deg: 1.422, drag_rise: 0.2128}
  - {speed_m_s: 340.0, trim_throttle: 0.3516, accel_max_m_s2: 9.651, accel_min_m_s2: -3.343,
    trim_alpha_deg: 1.357, drag_rise: 0.2023}
  - {speed_m_s: 360.0, trim_throttle: 0.3539, accel_max_m_s2: 9.804, accel_min_m_s2: -3.535,
    trim_alpha_deg: 1.337, drag_rise: 0.1924}
  - {speed_m_s: 380.0, trim_throttle: 0.357, accel_max_m_s2: 9.927, accel_min_m_s2: -3.759,
    trim_alpha_deg: 1.372, drag_rise: 0.183}
  - {speed_m_s: 400.0, trim_throttle: 0.3607, accel_max_m_s2: 9.873, accel_min_m_s2: -4.021,
    trim_alpha_deg: 1.478, drag_rise: 0.174}
  - {speed_m_s: 420.0, trim_throttle: 0.3664, accel_max_m_s2: 9.635, accel_min_m_s2: -4.345,
    trim_alpha_deg: 1.697, drag_rise: 0.1648}
- alt_m: 7500.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 100.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 120.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 140.0, trim_throttle: 0.2887, accel_max_m_s2: 7.578, accel_min_m_s2: -1.207,
    trim_alpha_deg: 7.34, drag_rise: 0.7792}
  - {speed_m_s: 160.0, trim_throttle: 0.3032, accel_max_m_s2: 7.746, accel_min_m_s2: -1.393,
    trim_alpha_deg: 5.603, drag_rise: 0.3193}
  - {speed_m_s: 180.0, trim_throttle: 0.3186, accel_max_m_s2: 7.802, accel_min_m_s2: -1.607,
    trim_alpha_deg: 4.637, drag_rise: 0.3072}
  - {speed_m_s: 200.0, trim_throttle: 0.3302, accel_max_m_s2: 7.851, accel_min_m_s2: -1.822,
    trim_alpha_deg: 3.941, drag_rise: 0.2954}
  - {speed_m_s: 220.0, trim_throttle: 0.3394, accel_max_m_s2: 7.969, accel_min_m_s2: -2.016,
    trim_alpha_deg: 3.342, drag_rise: 0.2851}
  - {speed_m_s: 240.0, trim_throttle: 0.3483, accel_max_m_s2: 8.063, accel_min_m_s2: -2.22,
    trim_alpha_deg: 2.896, drag_rise: 0.2716}
  - {speed_m_s: 260.0, trim_throttle: 0.3529, accel_max_m_s2: 8.151, accel_min_m_s2: -2.436,
    trim_alpha_deg: 2.564, drag_rise: 0.2591}
  - {speed_m_s: 280.0, trim_throttle: 0.3551, accel_max_m_s2: 8.258, accel_min_m_s2: -2.602,
    trim_alpha_deg: 2.318, drag_rise: 0.247}
  - {speed_m_s: 300.0, trim_throttle: 0.3579, accel_max_m_s2: 8.361, accel_min_m_s2: -2.756,
    trim_alpha_deg: 2.144, drag_rise: 0.2354}
  - {speed_m_s: 320.0, trim_throttle: 0.3599, accel_max_m_s2: 8.464, accel_min_m_s2: -2.924,
    trim_alpha_deg: 2.033, drag_rise: 0.2242}
  - {speed_m_s: 340.0, trim_throttle: 0.3615, accel_max_m_s2: 8.598, accel_min_m_s2: -3.105,
    trim_alpha_deg: 1.983, drag_rise: 0.2135}
  - {speed_m_s: 360.0, trim_throttle: 0.3641, accel_max_m_s2: 8.732, accel_min_m_s2: -3.303,
    trim_alpha_deg: 2.0, drag_rise: 0.203}
  - {speed_m_s: 380.0, trim_throttle: 0.3677, accel_max_m_s2: 8.818, accel_min_m_s2: -3.533,
    trim_alpha_deg: 2.101, drag_rise: 0.1927}
  - {speed_m_s: 400.0, trim_throttle: 0.3728, accel_max_m_s2: 8.673, accel_min_m_s2: -3.82,
    trim_alpha_deg: 2.326, drag_rise: 0.182}
  - {speed_m_s: 420.0, trim_throttle: 0.382, accel_max_m_s2: 8.279, accel_min_m_s2: -4.216,
    trim_alpha_deg: 2.775, drag_rise: 0.1695}
- alt_m: 9000.0
  points:
  - {speed_m_s: 80.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 100.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 120.0, trim_throttle: null, accel_max_m_s2: null, accel_min_m_s2: null,
    trim_alpha_deg: null, drag_rise: null}
  - {speed_m_s: 140.0, trim_throttle: 0.337, accel_max_m_s2: 5.841, accel_min_m_s2: -1.298,
    trim_alpha_deg: 9.154, drag_rise: 1.0456}
  - {speed_m_s: 160.0, trim_throttle: 0.3101, accel_max_m_s2: 6.684, accel_min_m_s2: -1.219,
    trim_alpha_deg: 6.834, drag_rise: 0.3812}
  - {speed_m_s: 180.0, trim_throttle: 0.325, accel_max_m_s2: 6.748, accel_min_m_s2: -1.391,
    trim_alpha_deg: 5.677, drag_rise: 0.3136}
  - {speed_m_s: 200.0, trim_throttle: 0.3259, accel_max_m_s2: 6.796, accel_min_m_s2: -1.524,
    trim_alpha_deg: 4.858, drag_rise: 0.303}
  - {speed_m_s: 220.0, trim_throttle: 0.3259, accel_max_m_s2: 6.882, accel_min_m_s2: -1.579,
    trim_alpha_deg: 4.265, drag_rise: 0.2924}
  - {speed_m_s: 240.0, trim_throttle: 0.3266, accel_max_m_s2: 6.988, accel_min_m_s2: -1.643,
    trim_alpha_deg: 3.794, drag_rise: 0.282}
  - {speed_m_s: 260.0, trim_throttle: 0.3422, accel_max_m_s2: 7.084, accel_min_m_s2: -1.762,
    trim_alpha_deg: 3.407, drag_rise: 0.2699}
  - {speed_m_s: 280.0, trim_throttle: 0.3582, accel_max_m_s2: 7.184, accel_min_m_s2: -2.065,
    trim_alpha_deg: 3.13, drag_rise: 0.2569}
  - {speed_m_s: 300.0, trim_throttle: 0.3723, accel_max_m_s2: 7.277, accel_min_m_s2: -2.38,
    trim_alpha_deg: 2.943, drag_rise: 0.245}
  - {speed_m_s: 320.0, trim_throttle: 0.3755, accel_max_m_s2: 7.366, accel_min_m_s2: -2.72,
    trim_alpha_deg: 2.841, drag_rise: 0.2338}
  - {speed_m_s: 340.0, trim_throttle: 0.3774, accel_max_m_s2: 7.479, accel_min_m_s2: -2.922,
    trim_alpha_deg: 2.825, drag_rise: 0.2226}
  - {speed_m_s: 360.0, trim_throttle: 0.3808, accel_max_m_s2: 7.578, accel_min_m_s2: -3.126,
    trim_alpha_deg: 2.911, drag_rise: 0.2112}
  - {speed_m_s: 380.0, trim_throttle: 0.3855, accel_max_m_s2: 7.602, accel_min_m_s2: -3.379,
    trim_alpha_deg: 3.137, drag_rise: 0.1997}
  - {speed_m_s: 400.0, trim_throttle: 0.394, accel_max_m_s2: 7.314, accel_min_m_s2: -3.726,
    trim_alpha_deg: 3.599, drag_rise: 0.1961}
  - {speed_m_s: 420.0, trim_throttle: 0.4099, accel_max_m_s2: 6.635, accel_min_m_s2: -4.223,
    trim_alpha_deg: 4.361, drag_rise: 0.1942}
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
  - {speed_m_s: 160.0, trim_throttle: 0.3397, accel_max_m_s2: 5.07, accel_min_m_s2: -1.161,
    trim_alpha_deg: 8.548, drag_rise: 1.1309}
  - {speed_m_s: 180.0, trim_throttle: 0.3301, accel_max_m_s2: 5.532, accel_min_m_s2: -1.196,
    trim_alpha_deg: 7.004, drag_rise: 0.4711}
  - {speed_m_s: 200.0, trim_throttle: 0.3272, accel_max_m_s2: 5.58, accel_min_m_s2: -1.266,
    trim_alpha_deg: 6.016, drag_rise: 0.309}
  - {speed_m_s: 220.0, trim_throttle: 0.3257, accel_max_m_s2: 5.656, accel_min_m_s2: -1.299,
    trim_alpha_deg: 5.303, drag_rise: 0.2998}
  - {speed_m_s: 240.0, trim_throttle: 0.3276, accel_max_m_s2: 5.733, accel_min_m_s2: -1.34,
    trim_alpha_deg: 4.787, drag_rise: 0.2905}
  - {speed_m_s: 260.0, trim_throttle: 0.3475, accel_max_m_s2: 5.801, accel_min_m_s2: -1.522,
    trim_alpha_deg: 4.417, drag_rise: 0.2813}
  - {speed_m_s: 280.0, trim_throttle: 0.3648, accel_max_m_s2: 5.879, accel_min_m_s2: -1.794,
    trim_alpha_deg: 4.163, drag_rise: 0.2723}
  - {speed_m_s: 300.0, trim_throttle: 0.3784, accel_max_m_s2: 5.95, accel_min_m_s2: -2.086,
    trim_alpha_deg: 4.011, drag_rise: 0.2634}
  - {speed_m_s: 320.0, trim_throttle: 0.3806, accel_max_m_s2: 6.019, accel_min_m_s2: -2.343,
    trim_alpha_deg: 3.936, drag_rise: 0.2536}
  - {speed_m_s: 340.0, trim_throttle: 0.3846, accel_max_m_s2: 6.082, accel_min_m_s2: -2.521,
    trim_alpha_deg: 3.989, drag_rise: 0.2452}
  - {speed_m_s: 360.0, trim_throttle: 0.3907, accel_max_m_s2: 6.115, accel_min_m_s2: -2.727,
    trim_alpha_deg: 4.156, drag_rise: 0.2358}
  - {speed_m_s: 380.0, trim_throttle: 0.3991, accel_max_m_s2: 6.05, accel_min_m_s2: -3.01,
    trim_alpha_deg: 4.484, drag_rise: 0.2245}
  - {speed_m_s: 400.0, trim_throttle: 0.4141, accel_max_m_s2: 5.608, accel_min_m_s2: -3.418,
    trim_alpha_deg: 5.086, drag_rise: 0.2097}
  - {speed_m_s: 420.0, trim_throttle: 0.4362, accel_max_m_s2: 4.952, accel_min_m_s2: -3.913,
    trim_alpha_deg: 5.846, drag_rise: 0.1918}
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
  - {speed_m_s: 180.0, trim_throttle: 0.392, accel_max_m_s2: 3.715, accel_min_m_s2: -1.271,
    trim_alpha_deg: 9.228, drag_rise: 0.995}
  - {speed_m_s: 200.0, trim_throttle: 0.3327, accel_max_m_s2: 4.347, accel_min_m_s2: -1.03,
    trim_alpha_deg: 7.653, drag_rise: 0.9467}
  - {speed_m_s: 220.0, trim_throttle: 0.3309, accel_max_m_s2: 4.4, accel_min_m_s2: -1.058,
    trim_alpha_deg: 6.761, drag_rise: 0.3058}
  - {speed_m_s: 240.0, trim_throttle: 0.3343, accel_max_m_s2: 4.461, accel_min_m_s2: -1.094,
    trim_alpha_deg: 6.116, drag_rise: 0.2976}
  - {speed_m_s: 260.0, trim_throttle: 0.3519, accel_max_m_s2: 4.509, accel_min_m_s2: -1.263,
    trim_alpha_deg: 5.656, drag_rise: 0.2892}
  - {speed_m_s: 280.0, trim_throttle: 0.3681, accel_max_m_s2: 4.559, accel_min_m_s2: -1.47,
    trim_alpha_deg: 5.345, drag_rise: 0.2807}
  - {speed_m_s: 300.0, trim_throttle: 0.3805, accel_max_m_s2: 4.602, accel_min_m_s2: -1.694,
    trim_alpha_deg: 5.163, drag_rise: 0.272}
  - {speed_m_s: 320.0, trim_throttle: 0.3851, accel_max_m_s2: 4.624, accel_min_m_s2: -1.875,
    trim_alpha_deg: 5.105, drag_rise: 0.2629}
  - {speed_m_s: 340.0, trim_throttle: 0.392, accel_max_m_s2: 4.64, accel_min_m_s2: -2.049,
    trim_alpha_deg: 5.18, drag_rise: 0.253}
  - {speed_m_s: 360.0, trim_throttle: 0.4018, accel_max_m_s2: 4.616, accel_min_m_s2: -2.271,
    trim_alpha_deg: 5.421, drag_rise: 0.2418}
  - {speed_m_s: 380.0, trim_throttle: 0.4159, accel_max_m_s2: 4.501, accel_min_m_s2: -2.577,
    trim_alpha_deg: 5.903, drag_rise: 0.2279}
  - {speed_m_s: 400.0, trim_throttle: 0.4405, accel_max_m_s2: 3.997, accel_min_m_s2: -3.05,
    trim_alpha_deg: 6.816, drag_rise: 0.2081}
  - {speed_m_s: 420.0, trim_throttle: 0.4678, accel_max_m_s2: 3.418, accel_min_m_s2: -3.479,
    trim_alpha_deg: 7.579, drag_rise: 0.4054}
