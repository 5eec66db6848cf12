# What accuracy costs (README): the flat c-phi slope of studies/validation/slope_cphi.yaml
# (2:1, phi = 20 deg, c / (gamma H) = 0.05, no foundation, gravity increase) at 10, 20
# and 40 particles per height, with nu = 0.45.
#   cargo run --release -- run studies/accuracy/slope_cphi_spacing.yaml --out outputs/accuracy/slope_cphi_spacing
#   cargo run --release -- summarize outputs/accuracy/slope_cphi_spacing --accuracy --reference 3.39
# Why nu: with nu = 0.3 (K0 = 0.43) its level ground is plastic from F = 0.398, before
# the first level; with nu >= 0.37 (K0 >= 0.58; Jaky's K0 = 1 - sin(phi) = 0.66 for
# phi = 20 deg is nu = 0.40) the ground never yields. Reference: Bishop's simplified
# method, F_g = 3.39 (associated limit analysis; with psi = 0 a lower collapse factor is
# expected). With the plain SPH divergence (numerics.kernel_correction: false) the SF is
# 5.00 / 3.94 / 3.72; with the corrected one 4.25 / 3.48 / 3.23 (2026-12-24).
# About 5 minutes on one core.
name: slope-cphi-spacing
seed: 1
scene:
  kind: slope
  height: 10.0
  angle: 26.565
  crest: 10.0
  toe: 5.0
  base: 0.0
  spacing: 0.5
  smoothing_ratio: 1.3
material:
  model: mohr_coulomb
  density: 2000.0
  youngs_modulus: 1.0e8
  poisson_ratio: 0.45
  cohesion: 9810.0
  friction_angle: 20.0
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
  # The Bonet-Lok corrected divergence: with the plain one a sheared slip band
  # compresses and gains frictional strength (README "What accuracy costs").
  kernel_correction: true
  damping: adaptive
  equilibrium_tolerance: 1.0e-4
run:
  max_steps: 60000
design:
  grid: {scene.spacing: [1.0, 0.5, 0.25]}
