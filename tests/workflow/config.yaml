# The tiny test campaign (tests/workflow): merged over config/config.yaml with --configfile.
# A 780 m track of two curves, coarse grids, 2 iterations, 2 strategies: the whole workflow in about a minute.
campaign: tiny
track:
  source: tests/workflow/track.csv
contact:
  shift_step_m: 1.0e-4
simulation:
  output_rate_hz: 50.0
strategies:
  - global
  - local-three
max_iterations: 2
# Longer smoothing than the default (5 mm, no profile smoothing): the short track concentrates the wear, and
# with 5 mm the first step changes the tread curvature by a few 1/m, comparable with the UIC60 crown's
# 3.3 1/m; the nearly conformal pair then has a Hertz relative curvature B near 0 and the simulation returns
# patches up to 40 mm wide, beyond the rail head (docs/workflow.md, "Known limitation").
update:
  smoothing_cutoff_mm: 20.0
  smooth_profile: true
  profile_smoothing_cutoff_mm: 10.0
