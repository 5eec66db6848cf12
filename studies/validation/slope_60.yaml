# A 60-degree slope in undrained clay (phi = 0), elastic-perfectly plastic.
# Taylor (1937) / Chen (1975): N = F gamma H / c = 5.25.
name: slope-60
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
