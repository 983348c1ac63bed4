# Sections every row of examples/inventory.csv shares (bridge-check batch --defaults FILE).
# A cell of the inventory overrides the value given here; an empty cell keeps it.
line:
  min_speed: 40 km/h
analysis:
  n_modes: 3
report:
  project: Example line upgrade, 200 -> 250 km/h screening
  prepared_by: bridge-check batch example
  checked_by: "-"
  revision: A
