# What accuracy costs (README): the oscillating plate (its period) at spacings 5, 4, 3 and 2 mm (the plate is 20 mm thick), one run each.
#   cargo run --release -- run studies/accuracy/plate_spacing.yaml --out outputs/accuracy/plate_spacing
#   cargo run --release -- summarize outputs/accuracy/plate_spacing --accuracy --reference 0.254 --quantity period
# Reference: the analytic period of the clamped plate, 0.254 s (figures.period_expected).
# About 4 minutes on two cores.
name: plate-spacing
seed: 1
scene:
  kind: plate
  length: 0.2
  thickness: 0.02
  spacing: 0.002
  smoothing_ratio: 1.3
  clamp_length: 0.05
  tip_velocity_ratio: 0.05
material:
  model: elastic
  density: 1000.0
  youngs_modulus: 2.0e6
  poisson_ratio: 0.3975
  eos: linear
gravity: 0.0
numerics:
  kernel: cubic_spline
  cfl: 0.25
  artificial_viscosity: {alpha: 0.1, beta: 0.0}
  artificial_stress: 0.3
  hourglass: 1.25
  damping: none
run:
  until: {end_time: 0.8}
  output_every: 20
  max_steps: 10000000
design:
  grid: {scene.spacing: [0.005, 0.004, 0.003, 0.002]}
