# Identified on branch slalom-fit at 0c803f9: 20 s ride, seed 0, DE popsize 4 x 20 generations, least-squares polish to its xtol (24 evaluations); slalom contact loss = time on the rebound stop, wheel RMS per axle, front gas column fitted;
# its ensemble: config/vehicle_identified.ensemble.json. Validation: baja report seed --vehicle config/vehicle_identified.yaml
# Identified by `baja calibrate` against the seed's measured figures (chi^2 12.286 over 12 targets; base 36.727).
# Load after config/vehicle.yaml (later files win), or: baja report seed --vehicle THIS_FILE.
# 'undetermined' = the measured figures do not fix the value (it stays a stated assumption).
# Derived fitted keys: passive_damper.digressivity -> identified 0.2893 1 in [-0.5, 0.5] (undetermined, 1-sigma 0.245 = 0.85 x prior; good fits -0.4581..0.4564); passive_damper.rear_scale -> identified 0.72671 1 in [0.5, 2] (weak, 1-sigma 0.327 = 0.75 x prior; good fits 0.5036..1.54); passive_damper.rebound_ratio -> identified 1.7857 1 in [1, 4] (undetermined, 1-sigma 0.764 = 0.88 x prior; good fits 1.001..3.94); spring.front_gas_column_ratio -> identified 1.5682 1 in [0.8, 2.5] (weak, 1-sigma 0.343 = 0.70 x prior; good fits 0.825..2.482); spring.polytropic_exponent -> identified 1.1599 1 in [1, 1.4] (undetermined, 1-sigma 0.115 = 1.00 x prior; good fits 1..1.399)
/vehicle_simulator:
  ros__parameters:
    mass:
      unsprung_mass_front_kg: 12.89588  # identified 12.896 kg in [7, 18] (weak, 1-sigma 2.53 = 0.80 x prior; good fits 7.957..17.94)
      unsprung_mass_rear_kg: 10.395118  # identified 10.395 kg in [8, 20] (weak, 1-sigma 2.6 = 0.75 x prior; good fits 8.002..18.47)
    geometry:
      wheelbase_m: 1.6  # identified 1.6 m in [1.4, 1.75] (undetermined, 1-sigma 0.0927 = 0.92 x prior; good fits 1.425..1.749)
      front_axle_from_front_pivot_m: 0.022334787  # identified 0.022335 m in [-0.4, 0.15] (weak, 1-sigma 0.0835 = 0.53 x prior; good fits -0.2344..0.1423)
    installation:
      unit_lever_ratio_front: 0.69838283  # identified 0.69838 1 in [0.45, 0.85] (undetermined, 1-sigma 0.0982 = 0.85 x prior; good fits 0.4608..0.8296)
      unit_inclination_front_deg: 39.654263  # identified 39.654 deg in [10, 45] (undetermined, 1-sigma 8.7 = 0.86 x prior; good fits 11.48..44.81)
      unit_lever_ratio_rear: 0.54597318  # identified 0.54597 1 in [0.35, 0.7] (weak, 1-sigma 0.0702 = 0.69 x prior; good fits 0.441..0.6911)
      unit_inclination_rear_deg: 35.059149  # identified 35.059 deg in [10, 45] (undetermined, 1-sigma 8.8 = 0.87 x prior; good fits 10.42..44.92)
      mr_lever_ratio_front: 0.247  # identified 0.247 1 in [0.15, 0.35] (undetermined, 1-sigma 0.0577 = 1.00 x prior; good fits 0.15..0.3494)
      mr_lever_ratio_rear: 0.25174135  # identified 0.25174 1 in [0.12, 0.3] (undetermined, 1-sigma 0.0498 = 0.96 x prior; good fits 0.1318..0.2983)
    passive_damper:
      forces_front_n: [-1493.4091, -794.33327, -420.0, -191.78476, -28.894157, 0.0, 28.894157, 306.85561, 750.0, 1527.564, 2986.8182]  # follows from: passive_damper.digressivity, passive_damper.rear_scale, passive_damper.rebound_ratio
      forces_rear_n: [-1085.2786, -577.25169, -305.21913, -139.37233, -20.997737, 0.0, 20.997737, 222.99573, 545.03417, 1110.0994, 2170.5573]  # follows from: passive_damper.digressivity, passive_damper.rear_scale, passive_damper.rebound_ratio
      curve_scale: 1.3653225  # identified 1.3653 1 in [0.5, 3] (weak, 1-sigma 0.409 = 0.57 x prior; good fits 0.8422..2.832)
    spring:
      gas_column_rear_m: 0.22183539  # follows from: spring.front_gas_column_ratio, spring.polytropic_exponent
      gas_column_front_m: 0.3478786  # follows from: spring.front_gas_column_ratio, spring.polytropic_exponent
      polytropic_exponent: 1.1598633  # identified 1.1599 1 in [1, 1.4] (undetermined, 1-sigma 0.115 = 1.00 x prior; good fits 1..1.399)
    suspension:
      roll_centre_height_front_m: 0.0024978292  # identified 0.0024978 m in [0, 0.3] (weak, 1-sigma 0.0656 = 0.76 x prior; good fits 0..0.2673)
      roll_centre_height_rear_m: 0.26040611  # identified 0.26041 m in [0, 0.3] (undetermined, 1-sigma 0.0764 = 0.88 x prior; good fits 0..0.2984)
      camber_gain_front_deg_per_m: 0.0  # identified 0 deg/m in [0, 40] (undetermined, 1-sigma 11.4 = 0.99 x prior; good fits 0..39.66)
      camber_gain_rear_deg_per_m: 6.5425526  # identified 6.5426 deg/m in [0, 40] (undetermined, 1-sigma 11.5 = 0.99 x prior; good fits 0..39.58)
      unit_ratio_gradient_front_per_m: 0.057930835  # identified 0.057931 1/m in [-1.5, 1.5] (undetermined, 1-sigma 0.761 = 0.88 x prior; good fits -1.461..1.43)
      unit_ratio_gradient_rear_per_m: 0.98046939  # identified 0.98047 1/m in [-1.5, 1.5] (undetermined, 1-sigma 0.833 = 0.96 x prior; good fits -1.048..1.378)
      mr_ratio_gradient_front_per_m: 0.0  # identified 0 1/m in [-0.6, 0.6] (undetermined, 1-sigma 0.346 = 1.00 x prior; good fits -0.5932..0.5574)
      mr_ratio_gradient_rear_per_m: 0.0  # identified 0 1/m in [-0.6, 0.6] (undetermined, 1-sigma 0.344 = 0.99 x prior; good fits -0.5525..0.5484)
    steering:
      steering_arm_m: 0.052  # identified 0.052 m in [0.045, 0.1] (undetermined, 1-sigma 0.0159 = 1.00 x prior; good fits 0.04555..0.1)
