# bridge-check example: a train read from an axle file (my-train.csv, next to this file) on the
# 25 m span of the default example. The file's path is relative to this YAML file.
bridge:
  span: 25 m
  EI: 4.5e7 kN*m^2
  mass_per_length: 18 t/m
  damping_ratio: 0.01
train:
  name: made-up train (axle file)
  axles_file: my-train.csv
line:
  max_speed: 200 km/h
report:
  title: Resonance check - 25 m span, train from an axle file
