# A small brittle fissured slope (README "Crack-tip strength"): 10 m high, 45 degrees,
# 3 m toe and crest flats, brittle IKSPH rock (phi = 35 deg, st/c = 3.2, nu = 0.2, as in
# studies/paper/simple_slope.yaml, c = 145.8 kPa) with two steep fissures 2.5 m long
# inside the body (dip 60-90 deg, centred 2 m or more below the face), frictional
# fissures (phi_j = 30 deg), broken rock as a residual Mohr-Coulomb continuum
# (fracture.damaged: residual), strength reduction from F = 1 (gravity increase cannot
# fail this frictional mass: its plastic gravity factor is about 66), judged on the
# stress averaged over the critical distance l = 1 m (fracture.nonlocal_length;
# K_Ic = st*sqrt(pi*l) = 0.83 MPa*sqrt(m), a rock-mass figure). SF 3.406 at dx = 0.5 m,
# 3.609 at 0.25 m (+6.0%; README "Crack-tip strength").
#   nice -n 10 cargo run --release -- run studies/validation/fissured_slope.yaml --threads 1
#   ... --set scene.spacing=0.25                                         (halved)
#   ... --set fracture.nonlocal_length=null [--set scene.spacing=0.25]   (local, the paper's)
name: fissured-slope
seed: 2
scene:
  kind: slope
  height: 10.0
  angle: 45.0
  crest: 3.0
  toe: 3.0
  base: 0.0
  spacing: 0.5
  smoothing_ratio: 1.3
material:
  model: brittle
  density: 2000.0
  youngs_modulus: 1.0e9
  poisson_ratio: 0.2
  tensile_strength: 4.665e5
  cohesion: 1.458e5
  friction_angle: 35.0
gravity: 9.81
fracture: {coupling: pairwise, damaged: residual, nonlocal_length: 1.0}
fissures:
  count: 2
  friction_angle: 30.0  # smooth rock joints' basic friction (Barton & Choubey 1977: 25-35°)
  cohesion: 0.0  # open joints
  length: 2.5
  dip: {uniform: {min: 60.0, max: 90.0}}
  region: [[11.5, 1.5], [15.0, 5.5]]
analysis:
  method: strength_reduction
  start: 1.0
  step: 0.5
  tolerance: 0.02
  max_factor: 20.0
numerics:
  artificial_stress: 0.0
  damping: adaptive
  equilibrium_tolerance: 1.0e-4
run:
  max_steps: 15000
