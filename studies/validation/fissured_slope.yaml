# The paper's simple slope (studies/paper/simple_slope.yaml: 16 m, 45 degrees, brittle
# IKSPH rock, gravity increase) with two interior fissures (4 m long, dip 20-40 deg,
# centred in the body below the face, none daylighting), judged on the stress averaged
# over the critical distance l = 1 m (fracture.nonlocal_length; K_Ic = st*sqrt(pi*l)
# = 0.44 MPa*sqrt(m), a rock-mass figure). README "Crack-tip strength" compares
#   nice -n 10 cargo run --release -- run studies/validation/fissured_slope.yaml --threads 1
#   ... --set scene.spacing=0.25                              (halved)
#   ... --set fracture.nonlocal_length=null [--set scene.spacing=0.25]   (local, the paper's)
name: fissured-slope
seed: 2
scene:
  kind: slope
  height: 16.0
  angle: 45.0
  crest: 4.0
  toe: 4.0
  base: 0.0
  spacing: 0.5
  smoothing_ratio: 1.3
material:
  model: brittle
  density: 2000.0
  youngs_modulus: 1.0e9
  poisson_ratio: 0.2
  tensile_strength: 7.464e5
  cohesion: 2.3325e5
  friction_angle: 35.0
gravity: 9.81
fracture: {coupling: pairwise, damaged: contact, nonlocal_length: 1.0}
fissures:
  count: 2
  length: 3.0
  dip: {uniform: {min: 60.0, max: 90.0}}
  region: [[19.0, 3.0], [23.0, 9.0]]
analysis:
  method: gravity_increase
  start: 1.0
  step: 1.0
  tolerance: 0.02
  max_factor: 20.0
  failure_displacement: 0.2
numerics:
  artificial_stress: 0.0
  damping: adaptive
  equilibrium_tolerance: 1.0e-4
run:
  max_steps: 30000
