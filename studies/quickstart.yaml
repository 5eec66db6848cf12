# Quickstart: a small fissured slope, 6 runs, a minute or two on two cores.
#   cargo run --release -- run studies/quickstart.yaml
#   cargo run --release -- summarize outputs/quickstart
#
# A 20 m high, 60 degree slope at 1 m particle spacing (about 460 solid particles),
# elastic-perfectly plastic Mohr-Coulomb rock mass cut by 6 random fissures (RFGM,
# pairs across a fissure interact only through the frictional joint contact),
# analysed by the gravity increase method. The design compares short
# (mean 4 m) and long (mean 8 m) fissures, 3 replicates each. Replicate r of both
# cases uses the same random draws (common random numbers).
#
# Fissure faces are frictional joints (fissures.friction_angle 30 deg and
# fissures.cohesion 0, both required; README "Joints"), and the particles on a fissure are
# rock with the fissure as a weak plane (fissures.band, default joint): all 6 runs
# end ok, SF 3.25-4.75 against 4.5 without fissures (README "Quickstart"; a run whose
# cohesionless fissure daylights steeper than its friction angle would end
# `unstable_at_start`, its error column naming the fissure). About a minute on two
# cores, set-up included (47 s on an idle machine).
#
# Poisson's ratio 0.3 keeps the level ground behind the slope elastic under its own
# K0 loading to F = 10.4, far above every SF here, so gravity increase judges the slope
# and not the far field (`iksph run` notes a study where it does not).
#
# Deliberately coarse and loosely converged (tolerance 0.25 on SF, equilibrium 1e-3,
# at most 20,000 steps a level)
# so that it finishes quickly; for real numbers refine `scene.spacing`,
# `analysis.tolerance` and `numerics.equilibrium_tolerance`. (The brittle IKSPH
# material is available, `material.model: brittle`; at this coarse spacing its
# fissured slopes crack at their tips already under their own weight, see README.)
name: quickstart
seed: 1
scene:
  kind: slope
  height: 20.0
  angle: 60.0
  crest: 10.0
  toe: 5.0
  base: 5.0
  spacing: 1.0
material:
  model: mohr_coulomb
  density: 2500.0
  youngs_modulus: 1.0e9
  poisson_ratio: 0.3  # K0 = 0.43: level ground elastic to F = 10.4 (0.25 gives K0 = 0.33, phi = 30's active pressure: it yields from F = 1.98)
  cohesion: 1.5e5
  friction_angle: 30.0
  dilation_angle: 0.0
gravity: 9.81
fissures:
  count: 6
  friction_angle: 30.0  # smooth rock joints' basic friction (Barton & Choubey 1977: 25-35°)
  cohesion: 0.0  # open joints: a block steeper than 30° slides (unstable_at_start, naming the fissure)
  length: {normal: {mean: 6.0, sd: 1.0}}
  dip: {normal: {mean: 45.0, sd: 10.0}}
analysis:
  method: gravity_increase
  start: 1.0
  step: 1.0
  tolerance: 0.25
  max_factor: 8.0
numerics:
  artificial_stress: 0.0
  # The Bonet-Lok corrected divergence: with the plain one a sheared slip band
  # compresses and gains frictional strength (README "What accuracy costs").
  kernel_correction: true
  damping: adaptive
  equilibrium_tolerance: 1.0e-3
run:
  max_steps: 20000
design:
  grid: {fissures.length.normal.mean: [4.0, 8.0]}
  replicates: 3
