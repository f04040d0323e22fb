# Table 2 (docs/model.md, "Formation control"): fuzzy rule table for the adaptive factor of k_e and k_ec (AFFC).
# Loaded by gcs/fuzzy.py (FuzzySystemConfig); Mamdani min/max, centroid, compiled lookup grid.
#
# Inputs: quantised e* = k_e0 * e and ec* = k_ec0 * ec with the nominal (FC) quantisation
# factors, clipped to [-3, 3]. Output: the dimensionless factor f. The AFFC uses
#     k_e = f * k_e0,  k_ec = f * k_ec0,  k_u = k_u0 / f
# so a large factor (VL, small |e| and |ec|) magnifies small errors into the Table 1 universe
# (finer, more sensitive gain scheduling near the set point, less steady-state error) while
# shrinking the output scale; a small factor (VS, large |e| and |ec|) keeps large transients
# from saturating the Table 1 inputs and lets the full correction range act.
# Output universe [0.4, 1.6], seven evenly spaced triangles (peaks 0.4 0.6 ... 1.6). With the
# shoulder sets at the ends, the centroid spans about [0.467, 1.533]: f = 1.533 at e = ec = 0,
# f = 0.467 at the corners |e| = |ec| = 3, f = 1.0 on the M plateau.
name: table2_factor
description: "Table 2: adaptive factor for k_e and k_ec (k_u inversely)"
defuzz_method: centroid
grid_points: 241          # lookup grid 241 x 241 (spacing 0.025)
inputs:
  - name: e
    universe: [-3.0, 3.0]
    step: 0.05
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
  - name: factor
    universe: [0.4, 1.6]
    step: 0.01
    sets:
      - {label: VS, kind: trimf, params: [0.4, 0.4, 0.6]}
      - {label: S,  kind: trimf, params: [0.4, 0.6, 0.8]}
      - {label: MS, kind: trimf, params: [0.6, 0.8, 1.0]}
      - {label: M,  kind: trimf, params: [0.8, 1.0, 1.2]}
      - {label: ML, kind: trimf, params: [1.0, 1.2, 1.4]}
      - {label: L,  kind: trimf, params: [1.2, 1.4, 1.6]}
      - {label: VL, kind: trimf, params: [1.4, 1.6, 1.6]}
# rows: e = NL NM NS ZE PS PM PL; columns: ec = NL NM NS ZE PS PM PL
# Row NM, column PL: the paper's text prints row NM as "S MS M M M MS MS"; this table uses S.
# Every other cell makes the table symmetric under e -> -e (row NM = row PM) and ec -> -ec
# (each row a palindrome), and row PM ends in S; the printed MS is the one cell that would break
# both symmetries (docs/tuning.md, "Tables 1 and 2").
rules:
  - [VS, S,  MS, M,  MS, S,  VS]   # e NL
  - [S,  MS, M,  M,  M,  MS, S ]   # e NM
  - [MS, M,  M,  ML, M,  M,  MS]   # e NS
  - [M,  M,  L,  VL, L,  M,  M ]   # e ZE
  - [MS, M,  M,  ML, M,  M,  MS]   # e PS
  - [S,  MS, M,  M,  M,  MS, S ]   # e PM
  - [VS, S,  MS, M,  MS, S,  VS]   # e PL
