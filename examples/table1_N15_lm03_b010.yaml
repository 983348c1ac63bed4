# Paper Table 1 case: N = 15, l_m = 0.3 l, beta = 0.10 (Afghani Khoraskani et al. 2016).
# Any consistent l, EI, rhoA reproduce the same alpha; these give f_1 = 3.93 Hz.
bridge:
  span: 20                 # m
  EI: 1e+10               # N m^2
  mass_per_length: 10000   # kg/m
train:
  n_axles: 15
  spacing: 6              # m  (l_m = 0.3 l)
  axle_mass: 20000            # kg (beta = M/(rhoA l) = 0.10)
analysis:
  n_modes: 3
report:
  title: "Paper Table 1: N = 15, l_m = 0.3 l, beta = 0.10"
  structure_id: T1-N15-0.3-0.10
