# What accuracy costs (README): the vertical cut at 10 particles per height, swept over
# the analysis tolerance (analysis.tolerance: the width of the final SF bracket); one run per level, a few minutes on two cores.
#   cargo run --release -- run studies/accuracy/vertical_cut_analysis_tolerance.yaml --out outputs/accuracy/vertical_cut_analysis_tolerance
#   cargo run --release -- summarize outputs/accuracy/vertical_cut_analysis_tolerance --accuracy
# Reference: the finest level's SF (the spacing's own error is measured by
# vertical_cut_spacing.yaml).
name: vertical-cut-analysis-tolerance
seed: 1
scene:
  kind: slope
  height: 10.0
  angle: 90.0
  crest: 20.0
  toe: 0.0
  base: 0.0
  spacing: 1.0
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
  grid: {analysis.tolerance: [0.2, 0.1, 0.05, 0.02, 0.01]}
