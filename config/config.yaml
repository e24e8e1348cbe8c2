# The default campaign: the paper's experiment (DESIGN.md section 1; docs/workflow.md).
# Every key is checked against workflow/schemas/config.schema.yaml before any job starts; a key this file
# omits takes the schema's default. Lengths carry their unit in the key name; SI inside wearlib.

# Results go to results/<campaign>/.
campaign: reference

# The mission: "reference" = the paper's 20 km track of 38 curves (wearlib.track.reference_track), or the path
# of a track CSV with columns s_m, curvature_1pm, cant_mm, speed_kmh (wearlib.track.Track.from_csv).
track:
  source: reference

# Vehicle parameter file (wearlib.vehicle.load_vehicle): the Aln663-like diesel railcar.
vehicle: config/vehicles/aln663.yaml

# Initial profiles: "S1002" / "UIC60" are generated analytically (EN 13715, 60E1); anything else is a profile
# file (.csv, .prw, .prr) read by wearlib.profiles.read_profile.
profiles:
  wheel: S1002
  rail: UIC60
  # Slope at which the points of a rail *file* are stored: null = as the file says (wearlib files carry it;
  # otherwise as drawn); the Manchester file MBench_UIC60_v3.prr needs 0.025.
  rail_file_inclination: null

# Contact geometry (wearlib.contact.geometry.contact_table): rails inclined 1:40, standard gauge.
contact:
  gauge_m: 1.435
  flange_back_distance_m: 1.360
  rail_inclination: 0.025
  shift_min_m: -0.015
  shift_max_m: 0.015
  shift_step_m: 5.0e-5

# Vehicle-track simulation (wearlib.vehicle.simulate).
simulation:
  output_rate_hz: 100.0

# One cascade per strategy (DESIGN.md 4.7).
strategies:
  - global
  - local-three
  - local-original
  - local-linear
  - local-squared

# Iterations per cascade (simulate -> wear -> update); the DAG is static, a stopped cascade passes through.
# 6 iterations: `make run` took about 16 min on 2 cores (measured with longer smoothing; docs/workflow.md).
max_iterations: 6

# Wear model (mirrors wearlib.wear.config.DEFAULT_WEAR_CONFIG; a test checks they agree).
wear:
  hardness_pa: 2.6e+9        # hardness H of the softer material (ER7 wheel steel)
  wheel_share: 0.5           # share of the Archard volume on the wheel (paper eq. 1: k/2); the rest on the rail
  mu: 0.3                    # friction coefficient for FASTSIM
  G_pa: 82.0e+9              # shear modulus of steel
  nu: 0.28                   # Poisson ratio
  nx: 20                     # FASTSIM cells per strip (rolling direction), local strategies
  ny: 20                     # FASTSIM strips across the patch
  bound: parabolic           # FASTSIM traction bound: parabolic (original) or elliptic
  grid_step_m: 1.0e-4        # lateral grid of the accumulated wheel and rail depth (0.1 mm)
  rail_grid_min_m: -0.060   # rail lateral grid (rail profile coordinates): the head is +-37 mm wide, a
  rail_grid_max_m: 0.060    # gauge-corner patch of a worn pair reaches a few mm beyond its edge
  global_slip: creepage      # global sliding speed: creepage (V sqrt(xi^2+eta^2)) or creepage_and_spin
  map:                       # the paper's Table 1 (KTH map): zones in (sliding speed, pressure / hardness)
    name: KTH (seed paper Table 1)
    zones:
      - {name: mild1, k: 1.43e-4, v_m_s: "[0, 0.2)", p_over_h: "[0, 0.8)"}
      - {name: severe, k: 1.0e-3, v_m_s: "[0.2, 0.7]", p_over_h: "[0, 0.8)"}
      - {name: mild2, k: 1.43e-4, v_m_s: "(0.7, inf)", p_over_h: "[0, 0.8)"}
      - {name: seizure, k: 1.0e-2, v_m_s: "[0, inf)", p_over_h: "[0.8, inf)"}

# Step control, smoothing, profile update and stability (mirrors wearlib.update.config.DEFAULT_UPDATE_CONFIG).
update:
  wheel: ws1-mean
  step_control: max-depth
  max_depth_per_step_mm: 0.1
  distance_per_step_km: 1000.0
  smoothing_cutoff_mm: 5.0
  smooth_profile: false
  profile_smoothing_cutoff_mm: 2.0
  flange_back_limit_mm: -60.0
  field_side_limit_mm: 50.0
  limits:
    Sd_min_mm: 22.0
    Sh_max_mm: 36.0
    qR_min_mm: 6.5
    conicity_max: 0.4
  stability:
    max_curvature_per_mm: 0.25
    curvature_jump_per_mm: 0.1
