# A flat c-phi slope (issue 14): 2:1 (26.565 degrees), 10 m high, phi = 20 deg,
# c / (gamma H) = 0.05, no foundation (the firm base at the toe level),
# elastic-perfectly plastic Mohr-Coulomb, gravity increase.
# Reference (limit equilibrium, Bishop's simplified method, toe circle): the gravity
# factor F_g at which Bishop's FS with c/F_g is 1,
#   python3 bench/bishop.py --height 10 --angle 26.565 --crest 10 --toe 5 --base 0 \
#       --gamma 19620 --phi 20 --target 1.0 --fine      # -> c* ; F_g = 9810 / c*
# (see README "Verified figures").
name: slope-cphi
seed: 1
scene:
  kind: slope
  height: 10.0
  angle: 26.565
  crest: 10.0
  toe: 5.0
  base: 0.0
  spacing: 0.5
  smoothing_ratio: 1.3
material:
  model: mohr_coulomb
  density: 2000.0
  youngs_modulus: 1.0e8
  poisson_ratio: 0.3
  cohesion: 9810.0
  friction_angle: 20.0
  dilation_angle: 0.0
gravity: 9.81
analysis:
  method: gravity_increase
  start: 1.0
  step: 0.5
  tolerance: 0.02
  max_factor: 10.0
numerics:
  artificial_stress: 0.0
  # The Bonet-Lok corrected divergence: with the plain one a sheared slip band
  # compresses and gains frictional strength (README "What accuracy costs").
  kernel_correction: true
  damping: adaptive
  equilibrium_tolerance: 1.0e-4
run:
  max_steps: 20000
