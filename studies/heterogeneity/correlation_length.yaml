# Heterogeneity with and without a correlation length, at two particle spacings.
#   cargo run --release -- run studies/heterogeneity/correlation_length.yaml --threads 2
#   cargo run --release -- summarize outputs/heterogeneity-correlation-length
#
# An 8 m high, 45 degree brittle slope (the paper's simple slope at half size, the
# same stability number: c = 38.9 kPa, sigma_t = 3.2 c, phi = 35 deg), Weibull m = 10
# on E, c and sigma_t. The design crosses two spacings (16 and 32 particles per
# height) with two heterogeneity models:
#   correlation_length 0: one draw per particle (the paper's model): finer spacing
#     means more, smaller weak spots, so the rock mass itself changes with dx;
#   correlation_length 2 m: a Gaussian random field with correlation exp(-2 tau / l)
#     mapped to the same Weibull marginal, sampled at the particles from a grid fixed
#     by l and the body: the same rock mass, the same realisation, at any spacing.
# 4 replicates per case (new fields per replicate, common to all cases).
name: heterogeneity-correlation-length
seed: 3
scene:
  kind: slope
  height: 8.0
  angle: 45.0
  crest: 2.0
  toe: 2.0
  base: 0.0
  spacing: 0.5
material:
  model: brittle
  density: 2000.0
  youngs_modulus: 1.0e9
  poisson_ratio: 0.2
  tensile_strength: 1.244e5
  cohesion: 3.8875e4
  friction_angle: 35.0
gravity: 9.81
fracture: {coupling: pairwise, damaged: contact}
heterogeneity:
  weibull_m: 10
  properties: [youngs_modulus, cohesion, tensile_strength]
  mean_is: mean
  correlation_length: 2.0  # m, a quarter of the slope height; the design also runs 0 (the paper's per particle)
analysis:
  method: gravity_increase
  start: 1.0
  step: 0.5
  tolerance: 0.05
  max_factor: 10.0
numerics:
  artificial_stress: 0.0
  damping: adaptive
  equilibrium_tolerance: 1.0e-4
run:
  max_steps: 20000
design:
  grid: {scene.spacing: [0.5, 0.25], heterogeneity.correlation_length: [0.0, 2.0]}
  replicates: 4
