# What accuracy costs (README): the fissured brittle slope (strength reduction, residual friction) at spacings 0.5, 0.354 and 0.25 m (ratio sqrt 2; fracture.nonlocal_length = 1 m needs dx ≤ 0.5 m), one run each.
#   cargo run --release -- run studies/accuracy/fissured_slope_spacing.yaml --out outputs/accuracy/fissured_slope_spacing
#   cargo run --release -- summarize outputs/accuracy/fissured_slope_spacing --accuracy 
# Reference: its finest run (no analytic answer); about 6 minutes on two cores.
name: fissured-slope-spacing
seed: 2
scene:
  kind: slope
  height: 10.0
  angle: 45.0
  crest: 3.0
  toe: 3.0
  base: 0.0
  spacing: 0.5
  smoothing_ratio: 1.3
material:
  model: brittle
  density: 2000.0
  youngs_modulus: 1.0e9
  poisson_ratio: 0.2
  tensile_strength: 4.665e5
  cohesion: 1.458e5
  friction_angle: 35.0
gravity: 9.81
fracture: {coupling: pairwise, damaged: residual, nonlocal_length: 1.0}
fissures:
  count: 2
  friction_angle: 30.0  # smooth rock joints' basic friction (Barton & Choubey 1977: 25-35°)
  cohesion: 0.0  # open joints
  length: 2.5
  dip: {uniform: {min: 60.0, max: 90.0}}
  region: [[11.5, 1.5], [15.0, 5.5]]
analysis:
  method: strength_reduction
  start: 1.0
  step: 0.5
  tolerance: 0.02
  max_factor: 20.0
numerics:
  artificial_stress: 0.0
  damping: adaptive
  equilibrium_tolerance: 1.0e-4
run:
  max_steps: 15000
design:
  grid: {scene.spacing: [0.5, 0.35355, 0.25]}
