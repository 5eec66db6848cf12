# The paper's check of its method against Abaqus (Sec. 3.1.1, Fig. 4): a 1 m x 1 m
# specimen with one crack 1 m long through its centre, inclined at 45 deg, under a
# confining pressure of 1 MPa on its sides, loaded in compression by its platens; the
# paper compares the largest principal stress field (stress.png here). Abaqus' field
# is not printed, so this study cannot repeat the comparison; what it shows (README
# "The paper's Fig. 4"): the far field carries the applied stresses, the flaw's tips
# concentrate them, and the peak with and without the flaw.
#
# Material: the paper's specimen rock (Sec. 3.4: E 0.1 GPa, nu 0.2, sigma_t 8 MPa,
# c 2.5 MPa, phi 35 deg), homogeneous; the crack is a closed frictional joint
# (phi_j 30 deg); tension and shear judged on the stress averaged over l = 0.04 m.
# Loaded to an axial strain of 3%, about 3 MPa of axial stress, elastic and before
# the first crack (--set scene.max_strain=0.2 runs it to failure).
#
#   cargo run --release -- run studies/paper/confined_flaw.yaml --out outputs/confined-flaw
#   (2,600 particles, 2,000 steps, about 20 s on one core)
name: confined-flaw
seed: 4
scene:
  kind: specimen
  width: 1.0
  height: 1.0
  spacing: 0.02
  smoothing_ratio: 1.3
  strain_rate: 0.5
  confining_pressure: 1.0e6
  max_strain: 0.03
  stop_below: 0.5
material:
  model: brittle
  density: 2500.0
  youngs_modulus: 1.0e8
  poisson_ratio: 0.2
  tensile_strength: 8.0e6
  cohesion: 2.5e6
  friction_angle: 35.0
gravity: 0.0
fracture: {coupling: pairwise, damaged: contact, nonlocal_length: 0.04}
# One fissure whose centre is drawn from a 0.2 mm box at the specimen's centre.
fissures:
  count: 1
  length: 1.0
  dip: 45.0
  friction_angle: 30.0
  cohesion: 0.0  # an open flaw: the paper's cut slot carries no cohesion
  region: [[0.4999, 0.4999], [0.5001, 0.5001]]
numerics:
  artificial_stress: 0.0
  kernel_correction: true
  damping: none
run:
  output_every: 20
  max_steps: 1000000
