# Centre-cracked plate in uniaxial tension (issue 11 §2, tests/all/crack_tip.rs): a 36 mm
# square of brittle rock pulled apart by bonded, laterally free platens, with one
# horizontal fissure of length 2a = 12 mm across its centre, judged on the stress
# averaged over the critical distance l = 2 mm (fracture.nonlocal_length).
# Toughness from l: K_Ic = st*sqrt(pi*l) = 0.634 MPa*sqrt(m). LEFM: sf = K_Ic/sqrt(pi*a)
# = 4.62 MPa (infinite plate), 4.30 MPa with the secant width correction; the line
# method: sf = st*sqrt(l/(a + l)) = 4.0 MPa (infinite plate).
# Without the crack (--set fissures=null) the plate must fail at st = 8 MPa.
# Spacings in the test: 1, 0.75 and 0.5 mm (l = 2, 2.7 and 4 dx).
name: crack-plate
seed: 1
scene:
  kind: specimen
  load: tension
  width: 0.036
  height: 0.036
  spacing: 0.001
  smoothing_ratio: 1.3
  strain_rate: 4.0
  max_strain: 0.0012
  stop_below: 0.5
material:
  model: brittle
  density: 2500.0
  youngs_modulus: 1.0e10
  poisson_ratio: 0.2
  tensile_strength: 8.0e6
  cohesion: 1.0e7
  friction_angle: 35.0
gravity: 0.0
fracture: {coupling: pairwise, damaged: contact, nonlocal_length: 0.002}
fissures:
  count: 1
  friction_angle: 30.0  # acts only on closing faces; the plate's crack opens in tension
  cohesion: 0.0  # a cut crack
  length: 0.012
  dip: 0.0
  region: [[0.01799, 0.01799], [0.01801, 0.01801]]
numerics:
  artificial_stress: 0.0
  kernel_correction: true
  damping: none
run:
  until: equilibrium
  output_every: 5
  max_steps: 1000000
