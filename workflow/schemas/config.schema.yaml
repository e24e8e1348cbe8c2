# JSON schema of the campaign configuration (config/config.yaml and any --configfile merged over it).
# Snakemake validates the config against it before any job (Snakefile: validate(...)), filling in the
# defaults given here. additionalProperties: false everywhere, so a misspelt key fails with its name.
# The `wear` and `update` sections mirror wearlib.wear.config.DEFAULT_WEAR_CONFIG and
# wearlib.update.config.DEFAULT_UPDATE_CONFIG (tests/workflow/test_config.py checks they agree); wearlib
# validates them again with its own checks when a job starts.
$schema: "https://json-schema.org/draft/2020-12/schema"
description: wearlib campaign configuration
type: object
additionalProperties: false
required: [campaign, vehicle, strategies, max_iterations]

$defs:
  positive:
    type: number
    exclusiveMinimum: 0
  nonnegative:
    type: number
    minimum: 0

properties:
  campaign:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]*$"
    description: name of the campaign; results go to results/<campaign>/

  track:
    type: object
    additionalProperties: false
    default: {}
    properties:
      source:
        type: string
        minLength: 1
        default: reference
        description: '"reference" (the paper''s 20 km track) or a track CSV (s_m, curvature_1pm, cant_mm, speed_kmh)'

  vehicle:
    type: string
    minLength: 1
    description: vehicle parameter file (YAML) read by wearlib.vehicle.load_vehicle

  profiles:
    type: object
    additionalProperties: false
    default: {}
    properties:
      wheel:
        type: string
        minLength: 1
        default: S1002
        description: '"S1002" (generated) or a wheel profile file (.csv, .prw)'
      rail:
        type: string
        minLength: 1
        default: UIC60
        description: '"UIC60" (generated) or a rail profile file (.csv, .prr)'
      rail_file_inclination:
        type: [number, "null"]
        minimum: 0
        maximum: 0.1
        default: null
        description: slope at which a rail file's points are stored (null = as the file says, else as drawn)

  contact:
    type: object
    additionalProperties: false
    default: {}
    properties:
      gauge_m:
        type: number
        minimum: 1.0
        maximum: 1.7
        default: 1.435
      flange_back_distance_m:
        type: number
        minimum: 0.9
        maximum: 1.6
        default: 1.360
      rail_inclination:
        $ref: "#/$defs/nonnegative"
        maximum: 0.1
        default: 0.025
        description: rail cant as a slope (1:40 = 0.025)
      shift_min_m:
        type: number
        minimum: -0.03
        maximum: 0
        default: -0.015
      shift_max_m:
        type: number
        minimum: 0
        maximum: 0.03
        default: 0.015
      shift_step_m:
        $ref: "#/$defs/positive"
        maximum: 0.001
        default: 5.0e-5

  simulation:
    type: object
    additionalProperties: false
    default: {}
    properties:
      output_rate_hz:
        $ref: "#/$defs/positive"
        default: 100.0
        description: sampling rate of contacts.parquet (the wear integral's resolution)

  strategies:
    type: array
    minItems: 1
    uniqueItems: true
    items:
      type: string
      enum: [global, local-three, local-original, local-linear, local-squared]

  max_iterations:
    type: integer
    minimum: 1
    maximum: 999
    description: iterations per cascade (the DAG is static up to this count)

  wear:
    type: object
    additionalProperties: false
    default: {}
    properties:
      hardness_pa:
        $ref: "#/$defs/positive"
        default: 2.6e+9
      wheel_share:
        type: number
        minimum: 0
        maximum: 1
        default: 0.5
      mu:
        $ref: "#/$defs/positive"
        maximum: 10
        default: 0.3
      G_pa:
        $ref: "#/$defs/positive"
        default: 82.0e+9
      nu:
        type: number
        minimum: 0
        exclusiveMaximum: 0.5
        default: 0.28
      nx:
        type: integer
        minimum: 2
        maximum: 400
        default: 20
      ny:
        type: integer
        minimum: 2
        maximum: 400
        default: 20
      bound:
        enum: [parabolic, elliptic]
        default: parabolic
      grid_step_m:
        $ref: "#/$defs/positive"
        maximum: 0.01
        default: 1.0e-4
      rail_grid_min_m:
        type: number
        minimum: -1
        maximum: 1
        default: -0.060
      rail_grid_max_m:
        type: number
        minimum: -1
        maximum: 1
        default: 0.060
      global_slip:
        enum: [creepage, creepage_and_spin]
        default: creepage
      map:
        type: object
        additionalProperties: false
        required: [zones]
        description: wear map (default the paper's Table 1); wearlib checks zones for gaps and overlaps
        properties:
          name:
            type: string
          zones:
            type: array
            minItems: 1
            items:
              type: object
              additionalProperties: false
              required: [name, k, v_m_s, p_over_h]
              properties:
                name:
                  type: string
                k:
                  $ref: "#/$defs/nonnegative"
                v_m_s:
                  type: string
                  description: 'sliding-speed interval, e.g. "[0.2, 0.7]" or "(0.7, inf)"'
                p_over_h:
                  type: string
                  description: 'pressure / hardness interval, e.g. "[0, 0.8)"'

  update:
    type: object
    additionalProperties: false
    default: {}
    properties:
      wheel:
        type: string
        pattern: "^(ws1-mean|max|all-mean|ws[1-9][0-9]*_(left|right))$"
        default: ws1-mean
        description: which wheel's wear drives the update
      step_control:
        enum: [max-depth, distance]
        default: max-depth
      max_depth_per_step_mm:
        $ref: "#/$defs/positive"
        default: 0.1
      distance_per_step_km:
        $ref: "#/$defs/positive"
        default: 1000.0
      smoothing_cutoff_mm:
        $ref: "#/$defs/positive"
        default: 5.0
        description: cutoff wavelength of the Gaussian low-pass of the wear distribution
      smooth_profile:
        type: boolean
        default: false
      profile_smoothing_cutoff_mm:
        $ref: "#/$defs/positive"
        default: 2.0
      flange_back_limit_mm:
        type: number
        default: -60.0
      field_side_limit_mm:
        type: number
        default: 50.0
      limits:
        type: object
        additionalProperties: false
        default: {}
        properties:
          Sd_min_mm:
            $ref: "#/$defs/positive"
            default: 22.0
          Sh_max_mm:
            $ref: "#/$defs/positive"
            default: 36.0
          qR_min_mm:
            $ref: "#/$defs/positive"
            default: 6.5
          conicity_max:
            $ref: "#/$defs/positive"
            default: 0.4
      stability:
        type: object
        additionalProperties: false
        default: {}
        properties:
          max_curvature_per_mm:
            $ref: "#/$defs/positive"
            default: 0.25
          curvature_jump_per_mm:
            $ref: "#/$defs/positive"
            default: 0.1
