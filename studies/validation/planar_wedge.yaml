# Planar sliding on one daylighting joint (Hoek & Bray): gravity increase vs strength
# reduction against limit equilibrium. README "Joints".
#
# A 10 m high, 60 degree slope on a 2 m foundation; one joint dipping 35 degrees from a
# point 1 m up the face to the crest surface (it crosses the whole slope, so the wedge
# above it is free). The rock is strong (c = 5 MPa) so that only the joint can fail.
# Wedge: area 34.45 m2, W = 844.9 kN/m, joint length L = 15.69 m. Joint phi_j = 30 deg,
# c_j = 20 kPa:
#   FS (limit equilibrium) = (c_j L + W cos(theta) tan(phi_j)) / (W sin(theta)) = 1.472
#   critical gravity factor = c_j L / (W (sin(theta) - cos(theta) tan(phi_j))) = 3.69
# Run both:
#   iksph run studies/validation/planar_wedge.yaml --threads 1
#   iksph run studies/validation/planar_wedge.yaml --threads 1 --set analysis.method=strength_reduction
name: planar-wedge
seed: 1
scene:
  kind: slope
  height: 10.0
  angle: 60.0
  crest: 14.0
  toe: 4.0
  base: 2.0
  spacing: 0.5
material:
  model: mohr_coulomb
  density: 2500.0
  youngs_modulus: 1.0e9
  poisson_ratio: 0.25
  cohesion: 5.0e6
  friction_angle: 40.0
  dilation_angle: 0.0
gravity: 9.81
fissures:
  count: 1
  # the joint from (4.577, 3.0) on the face to (17.431, 12.0) on the crest surface,
  # extended by 1 m at both ends (into the air); centre (11.004, 7.5).
  region: [[11.00401, 7.49999], [11.00402, 7.50001]]
  length: 17.69
  dip: 35.0
  friction_angle: 30.0
  cohesion: 2.0e4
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
