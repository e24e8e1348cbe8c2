# The default campaign: the paper's experiment on its 20 km reference track (docs/workflow.md).
#
# This file names what the campaign runs. Every other setting (materials and friction, FASTSIM, contact
# geometry and patch model, simulation, wear, profile update and stop criteria) takes its default from
# wearlib.settings, where each setting is declared once with its unit, range and meaning; docs/configuration.md
# lists them all. To change one, add its section and key here or, better, in your own file merged over this one:
#     snakemake --cores 2 --configfile my.yaml
# e.g. my.yaml:
#     campaign: mu04
#     materials:
#       friction: 0.4
# `wearlib check-config config/config.yaml my.yaml --print` shows the complete resolved configuration.
# Units are in the key names: mm for lengths of the profile, wheelset and track, km for running distances.

# Results go to results/<campaign>/.
campaign: reference

# The mission: "reference" = the paper's 20 km track of 38 curves (wearlib.track.reference_track), or the path
# of a track CSV with columns s_m, curvature_1pm, cant_mm, speed_kmh (wearlib.track.Track.from_csv).
track:
  source: reference

# Vehicle parameter file (wearlib.vehicle.load_vehicle): the Aln663-like diesel railcar.
vehicle: config/vehicles/aln663.yaml

# Initial profiles: "S1002" / "UIC60" are generated analytically (EN 13715, 60E1); anything else is a profile
# file (.csv, .prw, .prr) read by wearlib.profiles.read_profile (profiles.rail_file_inclination: the slope at
# which a rail file's points are stored; the Manchester file MBench_UIC60_v3.prr needs 0.025).
profiles:
  wheel: S1002
  rail: UIC60

# One cascade per strategy: global (SIMPACK-like) and the local ones (the paper's slip-speed strategies).
strategies:
  - global
  - local-three
  - local-original
  - local-linear
  - local-squared

# Iterations per cascade (simulate -> wear -> update); the DAG is static, a stopped cascade passes through at
# about 1 s per iteration. Each cascade runs to its first stop (maintenance limit, update.max_distance_km,
# instability) or to this count: 14 x 5 cascades took 19 min 14 s on a 2-core machine (docs/update.md,
# "Long cascades"); with the default adaptive step control they reach 650-2,715 km.
max_iterations: 14

# The mission's load cases (docs/workflow.md, "Load cases"): by default one case {name: nominal, weight: 1}. Several
# weighted conditions, each simulated on its own, the mission wear their weighted sum, e.g.
#     load_cases:
#       - {name: dry, weight: 0.7}
#       - {name: wet, weight: 0.3, materials.friction: 0.15, simulation.speed_factor: 0.9}
