# What accuracy costs (README): the homogeneous compression specimen (its peak stress, Mohr-Coulomb criterion) at spacings 5, 3.54, 2.5 and 1.77 mm (ratio sqrt 2), one run each.
#   cargo run --release -- run studies/accuracy/ucs_spacing.yaml --out outputs/accuracy/ucs_spacing
#   cargo run --release -- summarize outputs/accuracy/ucs_spacing --accuracy --reference 9.605e6 --quantity peak_stress
# Reference: the Mohr-Coulomb UCS 2 c cos(phi) / (1 - sin(phi)) = 9.605 MPa.
# About 20 s on two cores.
name: ucs-spacing
seed: 1
scene:
  kind: specimen
  width: 0.05
  height: 0.1
  spacing: 0.0025
  smoothing_ratio: 1.3
  strain_rate: 0.4
  confining_pressure: 0.0
  max_strain: 0.0015
material:
  model: brittle
  density: 2500.0
  youngs_modulus: 1.0e10
  poisson_ratio: 0.2
  tensile_strength: 1.0e8
  cohesion: 2.5e6
  friction_angle: 35.0
gravity: 0.0
fracture: {coupling: pairwise, damaged: contact}
numerics:
  artificial_stress: 0.0
  # The consistent Bonet-Lok correction: without it the particles beside the platen
  # corners, whose kernels are truncated by the free sides, carry a few per cent more
  # stress than the mean and fail first (peak 8% low at this spacing, 6% at half).
  kernel_correction: true
  damping: none
run:
  until: equilibrium
  output_every: 50
  max_steps: 1000000
design:
  grid: {scene.spacing: [0.005, 0.0035355, 0.0025, 0.0017678]}
