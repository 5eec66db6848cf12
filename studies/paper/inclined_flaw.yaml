# A single inclined flaw under uniaxial compression (issue 12 §5; the paper's Fig. 13:
# wing cracks start at a pre-existing fissure's tips and grow along the largest
# compression, as in Liu et al. 2020). A 50 x 100 mm specimen of brittle rock between
# bonded platens, one closed frictional flaw 16 mm long dipping 45 deg through its
# centre, loaded to just past its peak. Without the flaw (--set fissures=null) the
# same specimen carries much more (tests/all/wing_cracks.rs: the peaks, the crack
# origins and the wings' direction).
#
# Material: sigma_t = 8 MPa as in the paper's specimen (Sec. 3.4), a cohesion of
# 25 MPa so that shear does not pre-empt the tensile wings (UCS of the intact
# Mohr-Coulomb rock 96 MPa), E = 10 GPa, homogeneous (no Weibull), so that the cracks
# are the flaw's and not the weakest particle's. Tension is judged on the stress
# averaged over l = 2 mm (fracture.nonlocal_length; K_Ic = sigma_t sqrt(pi l)
# = 0.63 MPa sqrt(m)), so the initiation stress does not depend on the spacing.
#
#   cargo run --release -- run studies/paper/inclined_flaw.yaml --out outputs/inclined-flaw
#   (5,300 particles, 7,800 steps, 2-4 minutes on one core; damage.png shows the wings)
name: inclined-flaw
seed: 3
scene:
  kind: specimen
  width: 0.05
  height: 0.1
  spacing: 0.001
  smoothing_ratio: 1.3
  strain_rate: 2.0
  confining_pressure: 0.0
  max_strain: 0.0024
  stop_below: 0.5
material:
  model: brittle
  density: 2500.0
  youngs_modulus: 1.0e10
  poisson_ratio: 0.2
  tensile_strength: 8.0e6
  cohesion: 2.5e7
  friction_angle: 35.0
gravity: 0.0
fracture: {coupling: pairwise, damaged: contact, nonlocal_length: 0.002}
# One fissure whose centre is drawn from a 20 micron box at the specimen's centre.
fissures:
  count: 1
  length: 0.016
  dip: 45.0
  friction_angle: 30.0
  cohesion: 0.0  # an open flaw: the paper's cut slot carries no cohesion
  region: [[0.02499, 0.04999], [0.02501, 0.05001]]
numerics:
  artificial_stress: 0.0
  kernel_correction: true
  damping: none
run:
  output_every: 20
  max_steps: 1000000
