# Homogeneous brittle specimen in uniaxial compression between frictionless platens.
# Tensile strength is high so shear governs: the peak must be the Mohr-Coulomb UCS
# 2c cos(phi)/(1 - sin(phi)) = 9.61 MPa (c = 2.5 MPa, phi = 35 deg).
name: ucs-homogeneous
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
