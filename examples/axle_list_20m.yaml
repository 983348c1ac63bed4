# bridge-check example: a short train written as an inline axle list (position from the leading
# axle; each axle with a load or a mass), on a 20 m span.
bridge:
  span: 20 m
  EI: 1.6e7 kN*m^2
  mass_per_length: 12 t/m
  damping_ratio: 0.015
train:
  name: two-car unit (inline axles)
  axles:
    - {position: 0 m, load: 160 kN}
    - {position: 2.7 m, load: 160 kN}
    - {position: 16.3 m, load: 160 kN}
    - {position: 19.0 m, load: 160 kN}
    - {position: 22.6 m, mass: 14 t}
    - {position: 25.3 m, mass: 14 t}
    - {position: 38.9 m, mass: 14 t}
    - {position: 41.6 m, mass: 14 t}
line:
  max_speed: 160 km/h
report:
  title: Resonance check - 20 m span, inline axle list
