# Parameters fitted by `baja calibrate`: one line each (key, plausible range [lo, hi] in the
# key's unit, where the range comes from). A key is a float leaf of config/vehicle.yaml
# (unit and hard limits from baja_sim/vehicle_params.py) or a derived key of
# baja_sim/calibrate/space.py (DERIVED: passive curve shape, gas exponent). The study (the
# dissertation "Controllable suspension design using magnetorheological fluid", University
# of Pretoria; "seed" in a source below) gives none of these values (reference sheet: "NOT
# given"); the ranges are Baja-class.
parameters:
  - {key: geometry.wheelbase_m, lo: 1.40, hi: 1.75, source: "assumption: SAE Baja wheelbases 1.4-1.75 m (seed gives none)"}
  - {key: geometry.front_axle_from_front_pivot_m, lo: -0.40, hi: 0.15, source: "assumption: tilt-test pivot R (Fig. 4-3 missing) 0.15 m ahead to 0.40 m behind the front axle line; front static share about 35-70 %"}
  - {key: mass.unsprung_mass_front_kg, lo: 7.0, hi: 18.0, source: "assumption: wheel and tyre about 6 kg plus upright, hub, brake and half the wishbones; total about 300 kg (seed Ch. 4.2.4) is a target"}
  - {key: mass.unsprung_mass_rear_kg, lo: 8.0, hi: 20.0, source: "assumption: as the front plus the hub-reduction gearbox share (seed Ch. 4.1)"}
  - {key: installation.unit_lever_ratio_front, lo: 0.45, hi: 0.85, source: "assumption: +-30 % around the 30 % static-sag design value 0.64"}
  - {key: installation.unit_inclination_front_deg, lo: 10.0, hi: 45.0, source: "assumption: inclined unit between upper wishbone and body (seed Fig. 4-1, 4-26)"}
  - {key: installation.unit_lever_ratio_rear, lo: 0.35, hi: 0.70, source: "assumption: +-30 % around the design value 0.495"}
  - {key: installation.unit_inclination_rear_deg, lo: 10.0, hi: 45.0, source: "assumption: inclined unit between lower wishbone and body (seed Ch. 4.3)"}
  - {key: installation.mr_lever_ratio_front, lo: 0.15, hi: 0.35, source: "assumption: the 73 mm MR stroke spans most of the 180 mm unit stroke (seed Ch. 3.1, 4.5)"}
  - {key: installation.mr_lever_ratio_rear, lo: 0.12, hi: 0.30, source: "assumption: as the front; the ~24 mm measured rear droop at the MR damper (seed Ch. 5.3.1) is a target"}
  - {key: passive_damper.curve_scale, lo: 0.5, hi: 3.0, source: "assumption: the curves (seed Fig. 4-19) are missing; 0.5-3 x the assumed Baja-class curve"}
  - {key: passive_damper.rear_scale, lo: 0.5, hi: 2.0, source: "seed Ch. 4.2.3.3: front and rear curves differ (not by how much)"}
  - {key: passive_damper.rebound_ratio, lo: 1.0, hi: 4.0, source: "assumption: off-road dampers rebound 1-4 x compression at 0.25 m/s"}
  - {key: passive_damper.digressivity, lo: -0.5, hi: 0.5, source: "assumption: from markedly digressive to progressive around 0.25 m/s"}
  - {key: spring.polytropic_exponent, lo: 1.0, hi: 1.4, source: "seed Ch. 4.2.3.2: isothermal (measured at 0.01 Hz) to adiabatic nitrogen"}
  - {key: spring.front_gas_column_ratio, lo: 0.8, hi: 2.5, source: "seed Ch. 4.2.3.2: front and rear units differ in oil and gas volume, only the rear's 1330 N at 0.08 m is given; 0.8 (front column still 0.16 m, past the bump-stop onset) to 2.5 x the rear's: front wheel rate 1.25 to 0.4 x the equal-column value"}
  - {key: steering.steering_arm_m, lo: 0.045, hi: 0.10, source: "assumption: Baja steering arms 50-100 mm"}
  - {key: suspension.roll_centre_height_front_m, lo: 0.0, hi: 0.30, source: "assumption: SAE Baja double wishbones, static roll centre 0-300 mm above the ground (0: prismatic)"}
  - {key: suspension.roll_centre_height_rear_m, lo: 0.0, hi: 0.30, source: "assumption: as the front"}
  - {key: suspension.camber_gain_front_deg_per_m, lo: 0.0, hi: 40.0, source: "assumption: 0-1 deg of camber per 25 mm of bump (swing arms from infinite to 1.4 m)"}
  - {key: suspension.camber_gain_rear_deg_per_m, lo: 0.0, hi: 40.0, source: "assumption: as the front"}
  - {key: suspension.unit_ratio_gradient_front_per_m, lo: -1.5, hi: 1.5, source: "assumption: unit installation ratio changes by up to +-0.15 over +-0.1 m of travel (about +-30 %)"}
  - {key: suspension.unit_ratio_gradient_rear_per_m, lo: -1.5, hi: 1.5, source: "assumption: as the front"}
  - {key: suspension.mr_ratio_gradient_front_per_m, lo: -0.6, hi: 0.6, source: "assumption: MR ratio (about 0.2) changes by up to +-30 % over +-0.1 m of travel"}
  - {key: suspension.mr_ratio_gradient_rear_per_m, lo: -0.6, hi: 0.6, source: "assumption: as the front"}
