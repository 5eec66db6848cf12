# What accuracy costs (README): the 60 degree slope (phi = 0, gravity increase) at 10, 14, 20, 28 and 40 particles per height (ratio sqrt 2), one run each.
#   cargo run --release -- run studies/accuracy/slope_60_spacing.yaml --out outputs/accuracy/slope_60_spacing
#   cargo run --release -- summarize outputs/accuracy/slope_60_spacing --accuracy --reference 2.6758
# Reference: Taylor's stability number N = 5.25 for a 60 degree slope, F = 5.25 c / (gamma H) = 2.6758.
# About 16 minutes on two cores (the 40-per-height run is 14 of them).
name: slope-60-spacing
seed: 1
scene:
  kind: slope
  height: 10.0
  angle: 60.0
  crest: 20.0
  toe: 10.0
  base: 5.0
  spacing: 0.5
  smoothing_ratio: 1.3
material:
  model: mohr_coulomb
  density: 2000.0
  youngs_modulus: 1.0e8
  poisson_ratio: 0.3
  cohesion: 1.0e5
  friction_angle: 0.0
  dilation_angle: 0.0
gravity: 9.81
analysis:
  method: gravity_increase
  start: 1.0
  step: 0.5
  tolerance: 0.02
  max_factor: 10.0
numerics:
  artificial_stress: 0.0
  damping: adaptive
  equilibrium_tolerance: 1.0e-4
run:
  max_steps: 20000
design:
  grid: {scene.spacing: [1.0, 0.70711, 0.5, 0.35355, 0.25]}
