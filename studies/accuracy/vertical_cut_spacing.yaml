# What accuracy costs (README): the vertical cut (phi = 0, gravity increase) at 5, 10, 20 and 40 particles per height, one run each.
#   cargo run --release -- run studies/accuracy/vertical_cut_spacing.yaml --out outputs/accuracy/vertical_cut_spacing
#   cargo run --release -- summarize outputs/accuracy/vertical_cut_spacing --accuracy --reference 1.9266
# Reference: limit analysis N = F gamma H / c = 3.78, i.e. F = 3.78 c / (gamma H) = 1.9266.
# About 8 minutes on two cores (the 40-per-height run is most of it).
name: vertical-cut-spacing
seed: 1
scene:
  kind: slope
  height: 10.0
  angle: 90.0
  crest: 20.0
  toe: 0.0
  base: 0.0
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
  grid: {scene.spacing: [2.0, 1.0, 0.5, 0.25]}
