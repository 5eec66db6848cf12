# What accuracy costs (README): the vertical cut of vertical_cut_spacing.yaml with an
# undrained Poisson ratio, nu = 0.45, at 10, 20 and 40 particles per height.
#   cargo run --release -- run studies/accuracy/vertical_cut_undrained_spacing.yaml --out outputs/accuracy/vertical_cut_undrained_spacing
#   cargo run --release -- summarize outputs/accuracy/vertical_cut_undrained_spacing --accuracy --reference 1.9266
# Why nu: with nu = 0.3 (K0 = nu/(1 - nu) = 0.43) the level ground behind the cut yields
# under the gravity increase from F = 1.545 (physics::plasticity::
# level_ground_yield_factor), below the cut's own collapse at F = 1.93, and the SF then
# falls with refinement without converging (-9% from 20 to 40 per height, below the
# lower bound at 80). With nu = 0.45 (K0 = 0.82) the ground stays elastic to F = 4.86
# and the SF converges from above; a phi = 0 (undrained, total-stress) analysis has nu
# near 0.5 anyway. The limit load itself does not depend on nu.
# Reference: limit analysis N = F gamma H / c = 3.78, i.e. F = 1.9266.
# About 7 minutes on two cores (the 40-per-height run is most of it; nu = 0.45 doubles
# the steps: the bulk modulus is 4 times that at 0.3).
name: vertical-cut-undrained-spacing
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
  poisson_ratio: 0.45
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
  max_steps: 60000
design:
  grid: {scene.spacing: [1.0, 0.5, 0.25]}
