# Vertical cut in undrained clay (phi = 0), elastic-perfectly plastic Mohr-Coulomb,
# gravity increase. Limit analysis: N = F gamma H / c = 3.78 (bounds 3.64-3.83).
name: vertical-cut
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
