# A 1 m square of homogeneous elastic-brittle rock (E 10 GPa) between bonded platens,
# loaded in compression to 3-5 MPa: with confining_pressure = 0 the stress is
# uniaxial and uniform; with a confining pressure the lateral stress should be
# -p_c everywhere (tests/all/hard_cases.rs, the confined specimen).
name: confined-specimen
seed: 4
scene:
  kind: specimen
  width: 1.0
  height: 1.0
  spacing: 0.02
  smoothing_ratio: 1.3
  strain_rate: 0.05
  confining_pressure: 1.0e6
  max_strain: 0.0004
material:
  model: brittle
  density: 2500.0
  youngs_modulus: 1.0e10
  poisson_ratio: 0.2
  tensile_strength: 8.0e6
  cohesion: 2.5e6
  friction_angle: 35.0
gravity: 0.0
fracture: {coupling: pairwise, damaged: contact, nonlocal_length: 0.04}
numerics:
  artificial_stress: 0.0
  kernel_correction: true
  damping: none
run:
  output_every: 20
  max_steps: 100000
