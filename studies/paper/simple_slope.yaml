# The paper's simple slope (Sec. 3.1.2): 16 m high, 24 m long, 45 degrees, with the
# brittle IKSPH material, gravity increase. References: Geostudio 2.855, IKSPH 2.73.
#
# The paper does not print the material. Assumed here: the paper's rock ratios
# (phi = 35 deg, sigma_t / c = 3.2, nu = 0.2), rho = 2000 kg/m3, and the cohesion
# chosen so that Bishop's simplified method on this section gives Geostudio's 2.855:
#   python3 bench/bishop.py --height 16 --angle 45 --crest 4 --toe 4 --base 0 \
#       --gamma 19620 --phi 35 --target 2.855     # -> c = 77.75 kPa
# Broken rock keeps a cohesionless Mohr-Coulomb strength (fracture.damaged: residual,
# phi_r = the material's 35 deg), so one failure does not cascade through the body
# (README "The paper's simple slope": SF 3.547; damaged: contact gives 2.98).
# Section: 4 m toe flat + 16 m face + 4 m crest flat = 24 m; firm base at the toe.
name: simple-slope
seed: 1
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
  tensile_strength: 2.488e5
  cohesion: 7.775e4
  friction_angle: 35.0
gravity: 9.81
fracture: {coupling: pairwise, damaged: residual}
analysis:
  method: gravity_increase
  start: 1.0
  step: 0.5
  tolerance: 0.02
  max_factor: 10.0
numerics:
  artificial_stress: 0.0
  damping: adaptive
  equilibrium_tolerance: 1.0e-4
run:
  max_steps: 20000
