# Two parallel flaws under uniaxial compression (issue 12 §5; the paper's Fig. 14: how
# two fissures join depends on how much they overlap, as in Zhu et al. 2017). The
# specimen, rock and loading of studies/paper/inclined_flaw.yaml (50 x 100 mm, brittle
# rock with sigma_t = 8 MPa, c = 25 MPa, tension judged over l = 2 mm; bonded platens),
# with two closed frictional flaws 12 mm long dipping 45 deg, placed by hand
# (fissures.traces), 8 mm apart across their planes.
#
# Large overlap (as shipped): the flaws are offset by 4 mm along their direction, so
# they overlap over 8 mm of their 12; the paper (Fig. 14a): wings start at the tips and
# the rock bridge between the flaws cracks through.
# Small overlap: offset by 10 mm along their direction, 2 mm of overlap; the paper
# (Fig. 14b): wings from the outer tips, and the wings of the inner tips join:
#
#   cargo run --release -- run studies/paper/double_flaw.yaml --out outputs/double-flaw
#   cargo run --release -- run studies/paper/double_flaw.yaml --out outputs/double-flaw-small \
#       --set 'fissures.traces=[{centre: [0.025707, 0.056364], length: 0.012, dip: 45},
#                               {centre: [0.024293, 0.043636], length: 0.012, dip: 45}]'
#
# (centres 25 mm, 50 mm +- (s/2 t + d/2 n) with t, n the unit vectors along and across
# the flaws, s the offset along them and d = 8 mm across; 5,300 particles, a few
# minutes on one core; damage.png shows the cracks.)
name: double-flaw
seed: 5
scene:
  kind: specimen
  width: 0.05
  height: 0.1
  spacing: 0.001
  smoothing_ratio: 1.3
  strain_rate: 2.0
  confining_pressure: 0.0
  max_strain: 0.004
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
fissures:
  friction_angle: 30.0
  cohesion: 0.0  # an open flaw: the paper's cut slot carries no cohesion
  traces:
    - {centre: [0.023586, 0.054243], length: 0.012, dip: 45.0}
    - {centre: [0.026414, 0.045757], length: 0.012, dip: 45.0}
numerics:
  artificial_stress: 0.0
  kernel_correction: true
  damping: none
run:
  output_every: 20
  max_steps: 1000000
