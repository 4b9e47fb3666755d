# yaml-language-server: $schema=schema.json
# The SJTU flapping-wing vehicle: Chen et al., Appl. Sci. 2022, 12, 3509.
# 28 g, 21 cm wing span, 25 Hz, a string mechanism with a refined pulley.
# Its drive geometry is unpublished: what is not cited is marked
# "assumption", and the geometry is what optdesign designs inside the bounds.
name: sjtu2022
sources:
  - "[C22] Chen et al., Appl. Sci. 2022, 12, 3509: 28 g, 21 cm wing span, 25 Hz, string mechanism with a refined pulley"
  - "[Y23] Ye et al., Appl. Sci. 2023, 13, 13209: constraint forms (Eqs. 6-12), collision margin 0.75, radii >= 0.8 mm, redundancy range 0.7-0.85"
design:            # baseline (assumption): Ye-2023 proportions at the larger span
  r0: 1.8          # assumption
  r1: 1.4          # assumption
  r3: 1.8          # assumption
  d: 12.0          # assumption
  L: 38.0          # assumption
envelope:
  D_width: 9.0             # assumption
  D_span: 30.0             # assumption
  D_flapping_span: 210     # [C22] wing span
wing:
  length: 88.0             # assumption: 210/2 less the drive's half span
  redundancy: 0.8          # [Y23] inside the range
  clearance_reading: tip_mirror
stroke:
  target_deg: 145          # assumption: typical of 25 Hz insect-like wings
  tolerance_deg: 2.0       # assumption
  model: exact
collision_margin: 0.75     # [Y23]
manufacturing:
  r1_min: 0.8              # [Y23]
  r3_min: 0.8              # [Y23]
  min_radius_of_curvature: 0.3   # assumption
bounds:                    # assumption
  r0: {lower: 0.5, upper: 4.5}
  r1: {lower: 0.5, upper: 4.5}
  r3: {lower: 0.0, upper: 4.5}
  d: {lower: 4.0, upper: 15.0}
  L: {lower: 20.0, upper: 50.0}
objective: min_mismatch
solver: {starts: 8, seed: 0, max_iter: 300, nodes: 90}
tolerances:                # assumption: none published; a laboratory prototype of 3D-printed
                           # frame and machined gears, so uniform errors, larger where printed
  r0: 0.005                # assumption: machined gear
  r1: 0.01                 # assumption: printed refined pulley
  r3: 0.005                # assumption: machined bearing
  d: 0.01                  # assumption: printed frame bores
  L: 0.02                  # assumption: string stretch and knotting
  distribution: uniform    # assumption
  samples: 20000
  seed: 0
  yield: 0.95              # assumption
  assembly:                # model notes section 8
    phase: adjusted        # each build re-phased to its best phase by hand
    precision_deg: 1.0     # assumption: a hand-assembled laboratory prototype, as ye2023
plots:
  - [r1, r3]
  - [r0, r1]
# Near resonance, accepted: the loads stage warns that the optimum's 4th crank
# harmonic (40 Hz at 10 Hz) is within 15 % of its string-wing mode (37.2 Hz: r1 at
# its minimum 0.8, the assumed k = 20 N/mm, the Table 5 rod). This file designs for
# the kinematic stroke, as the article does, and its k is an assumption (Table 5's
# calibration, 85.5 N/mm, puts the mode near 77 Hz); problems/ye2023-flight.yaml
# designs for the stroke in flight, with the modes kept 15 % away (mode_separation).
loads:                     # optdesign loads; every number an assumption unless marked
  string: {stiffness: 20.0, pretension_um: 20.0, loss_factor: 0.05, smoothing_um: 0.5}   # assumption
  wing_load: {length: 80.0, radius: 0.75, density: 1550.0}   # assumption: the article's test rod [Y23, Section 5]
  air: {density: 1.2, drag_coefficient: 1.1}   # sea-level air; cylinder in cross-flow C_D 1.0-1.2
  losses: {bearing_friction: 0.003, bearing_bore_radius: 0.75, axle_friction: 0.2, axle_radius: 0.5, race_friction: 0.0, smoothing_speed: 1.0, drag_torque: 0.1}   # assumption: ball bearing mu 0.0015-0.005, pin mu 0.15-0.3 (model notes section 9)
  motor: {kt: 0.7, resistance: 1.5, no_load_current: 80.0, rotor_inertia: 0.1, viscous: 0.0, gear_ratio: 40.0, efficiency: 0.8, backward_efficiency: 0.75, regenerative: false}   # assumption: 8 mm coreless class; eta_b = 2 - 1/eta; a supply that sinks no current
  operating: {drive: frequency, frequency_hz: 10.0, voltage: 2.0, nodes: 360}   # assumption
