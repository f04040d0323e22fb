# Table 1 (docs/model.md, "Formation control"): fuzzy rule table for the PID gain corrections dKp / dKi / dKd.
# Loaded by gcs/fuzzy.py (FuzzySystemConfig). Mamdani: AND = min, implication = min (clip),
# aggregation = max, defuzzification = centroid. The system is compiled once into a lookup grid
# (grid_points x grid_points over the two input universes) and evaluated by bilinear interpolation.
#
# Inputs are the quantised error e* = k_e * e and error rate ec* = k_ec * ec (dimensionless,
# clipped to the universe [-n, n], n = 3). Outputs are dimensionless in [-3, 3]; the controller
# multiplies them by k_u = u_max / n (per channel and gain, config/controllers/fc.yaml) to get
# the gain corrections in the channel's gain units.
name: table1_pid_gains
description: "Table 1: dKp/dKi/dKd corrections from (e, ec)"
defuzz_method: centroid
grid_points: 241          # lookup grid: 241 x 241 nodes, spacing 0.025 over [-3, 3] (121 gives 1.1 % max error on dKd)
inputs:
  - name: e
    universe: [-3.0, 3.0]
    step: 0.05            # sampling of the universe (skfuzzy Antecedent universe); set vertices lie on it
    sets: &seven
      - {label: NL, kind: trimf, params: [-3.0, -3.0, -2.0]}
      - {label: NM, kind: trimf, params: [-3.0, -2.0, -1.0]}
      - {label: NS, kind: trimf, params: [-2.0, -1.0, 0.0]}
      - {label: ZE, kind: trimf, params: [-1.0, 0.0, 1.0]}
      - {label: PS, kind: trimf, params: [0.0, 1.0, 2.0]}
      - {label: PM, kind: trimf, params: [1.0, 2.0, 3.0]}
      - {label: PL, kind: trimf, params: [2.0, 3.0, 3.0]}
  - name: ec
    universe: [-3.0, 3.0]
    step: 0.05
    sets: *seven
outputs:
  - {name: dkp, universe: [-3.0, 3.0], step: 0.05, sets: *seven}
  - {name: dki, universe: [-3.0, 3.0], step: 0.05, sets: *seven}
  - {name: dkd, universe: [-3.0, 3.0], step: 0.05, sets: *seven}
# rows: e = NL NM NS ZE PS PM PL; columns: ec = NL NM NS ZE PS PM PL; cell "dKp/dKi/dKd"
rules:
  - [PL/NL/PS, PL/NL/NS, PM/NM/NL, PM/NM/NL, PS/NS/NL, ZE/ZE/NM, ZE/ZE/PS]   # e NL
  - [PL/NL/PS, PL/NL/PS, PM/NM/NL, PS/NS/NM, PS/NS/NM, ZE/ZE/NS, NS/ZE/ZE]   # e NM
  - [PM/NL/ZE, PM/NM/NS, PM/NS/NM, PS/NS/NM, ZE/ZE/NS, NS/PS/NS, NS/PS/ZE]   # e NS
  - [PM/NM/ZE, PM/NM/NS, PS/NS/NS, ZE/ZE/NS, NS/PS/NS, NM/PM/NS, NM/PM/ZE]   # e ZE
  - [PS/NM/ZE, PS/NS/ZE, ZE/ZE/ZE, NS/PS/ZE, NS/PS/ZE, NM/PL/ZE, NM/PL/ZE]   # e PS
  - [PS/ZE/PL, ZE/ZE/PS, NS/PS/PS, NM/PM/PS, NM/PM/PS, NM/PL/PS, NL/PL/PL]   # e PM
  - [ZE/ZE/PL, ZE/ZE/PM, NM/PS/PM, NM/PM/PS, NM/PM/PS, NL/PL/PS, NL/PL/PL]   # e PL
