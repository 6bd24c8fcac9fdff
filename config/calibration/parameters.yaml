# Parameters fitted by `baja calibrate`: one line each (key, plausible range [lo, hi] in the
# key's unit, where the range comes from). A key is a float leaf of config/vehicle.yaml
# (unit and hard limits from baja_sim/vehicle_params.py), one coordinate of a hard point
# (`hard_points_front.upper_inner_m[2]`: x, y, z = 0, 1, 2) or a derived key of
# baja_sim/calibrate/space.py (DERIVED: passive curve shape, gas columns). The dissertation
# gives none of these values; the ranges are Baja-class. The suspension is the double
# wishbones of config/vehicle.yaml: roll centres, camber and track change, installation
# ratios and bump steer follow from the points (none is a free input). Fixed, with their
# sources in config/vehicle.yaml: the wheelbase (the pitch-inertia rig's lever arm), the
# steering arm (the front hard points' tie-rod arm), the measured masses, CoM, inertias and
# spring pre-charges. Every candidate must also be buildable and drivable (the constraints
# of baja_sim/calibrate/experiments.py) before its chi^2 counts.
parameters:
  - {key: mass.unsprung_mass_front_kg, lo: 7.0, hi: 18.0, source: "assumption: wheel and tyre about 6 kg plus upright, hub, brake and half the wishbones (Ch. 4.3: unsprung parts from the team's solid models, not printed); total about 300 kg (Ch. 4.2.4) is a target"}
  - {key: mass.unsprung_mass_rear_kg, lo: 8.0, hi: 20.0, source: "assumption: as the front plus the hub-reduction gearbox share (Ch. 4.1)"}
  - {key: passive_damper.curve_scale, lo: 0.5, hi: 3.0, source: "assumption: the curves (Fig. 4-19) are missing; 0.5-3 x the assumed Baja-class curve"}
  - {key: passive_damper.rear_scale, lo: 0.5, hi: 2.0, source: "Ch. 4.2.3.3: front and rear curves differ (not by how much)"}
  - {key: passive_damper.rebound_ratio, lo: 1.0, hi: 4.0, source: "assumption: off-road dampers rebound 1-4 x compression at 0.25 m/s"}
  - {key: spring.front_gas_column_ratio, lo: 0.8, hi: 2.5, source: "Ch. 4.2.3.2: front and rear units differ in oil and gas volume, only the rear's 1330 N at 0.08 m is given; 0.8 to 2.5 x the rear's column"}
  - {key: "hard_points_front.unit_arm_m[1]", lo: 0.40, hi: 0.54, source: "assumption: the unit's mount on the upper wishbone (0.25..0.58 m: Ch. 4.3) between 45 and 90 % of the arm: unit installation ratio about 0.45-0.7"}
  - {key: "hard_points_rear.unit_arm_m[1]", lo: 0.34, hi: 0.50, source: "assumption: the unit's mount on the lower wishbone (0.2..0.6 m: Ch. 4.3) between 35 and 75 % of the arm: ratio about 0.35-0.55"}
  - {key: "hard_points_front.mr_arm_m[1]", lo: 0.27, hi: 0.34, source: "assumption: the MR damper's mount on the lower wishbone: MR ratio about 0.2-0.27, its 73 mm stroke (Ch. 3.1) spanning the unit's travel"}
  - {key: "hard_points_rear.mr_arm_m[1]", lo: 0.24, hi: 0.32, source: "assumption: as the front; the ~24 mm measured rear droop at the MR damper (Ch. 5.3.1) is a target"}
  - {key: "hard_points_front.upper_inner_m[2]", lo: 0.30, hi: 0.37, source: "assumption: the upper wishbone's inner pivot 60 mm below to 10 mm above its ball joint (0.36 m): front-view arms from parallel to converging on an instant centre about 1 m inboard"}
  - {key: "hard_points_rear.upper_inner_m[2]", lo: 0.30, hi: 0.37, source: "assumption: as the front"}
  - {key: tyre.vertical_damping_ratio, lo: 0.05, hi: 0.10, source: "pneumatic tyres are lightly damped, 0.05-0.1; the drop test (Ch. 4.2.4) rebounds for several oscillations (zeta < 0.18)"}
