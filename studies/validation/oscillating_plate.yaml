# Gray, Monaghan & Swift (2001) cantilever plate: L = 0.2 m, H = 0.02 m, E = 2 MPa,
# rho = 1000 kg/m3, nu = 0.3975, first bending mode with tip speed 0.05 c0.
# Expected period 0.254 s; the plate stays intact with artificial stress on.
# Hourglass control alpha = 1.25 (Ganzenmueller 2015) brings the small-amplitude
# (tip_velocity_ratio 0.01) period to -3.4% at dx 4 mm and +3.5% at dx 2 mm; without it
# the plate is 18-22% too soft (README, Known gaps). Artificial viscosity alpha 0.1,
# beta 0 (instead of 1, 1) does not change the period but loses less energy.
name: oscillating-plate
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
