# Table 1, condition A: fissure length fl = 10, 20, 30, 40 m (A1-A4), with 10
# replicates each (new fissures and heterogeneity per replicate; replicate r of every
# case shares its seed: common random numbers, so the cases compare pairwise).
#   40 runs:  cargo run --release -- run studies/paper/condition_a.yaml
#   summary:  cargo run --release -- summarize outputs/paper-condition-a
#   smoke test (2 runs, coarse, about a minute each):
#     cargo run --release -- run studies/paper/condition_a.yaml --out outputs/smoke-a \
#       --set scene.spacing=10.0 --set design.replicates=1 \
#       --set 'design.grid={fissures.length.normal.mean: [10.0, 40.0]}'
#
# Section (Fig. 6 of the paper gives only its extents, 486 m high and 509 m long, and
# calls it steep; this polygon approximates it): a 40 m foundation strip in front of
# the toe (x = 0-60 m), a face that steepens upward in four segments (56°, 60°, 63°,
# 66°; toe (60, 40) to crest edge (310, 486), 61° overall), and a 199 m crest plateau.
# The base y = 0 is fixed, the sides x = 0 and x = 509 m are rollers. Area 160 704 m².
#
# Rock mass (assumed: the paper gives properties only for its 50 x 100 mm specimen):
# rho = 2600 kg/m³, E = 10 GPa, nu = 0.25, tensile strength 1 MPa, cohesion 3 MPa,
# friction 40°, Weibull m = 10 on E, cohesion and tensile strength (the paper's
# homogeneity index), the material values being the Weibull means. The overburden at
# the base, rho g H = 12.4 MPa, is close to the rock-mass UCS 2c cos(phi)/(1 - sin(phi))
# = 12.9 MPa, so the slope is near its limit and SF lands in a range where the fissures
# matter.
#
# Brittle IKSPH rock (Eq. 8-9) judged on the stress averaged over a rock-mass length
# l = 20 m (fracture.nonlocal_length; README "Crack-tip strength": with the paper's
# local criterion a fissure tip's stress grows like 1/sqrt(dx) and the answer depends
# on the spacing), broken rock keeping a residual Mohr-Coulomb strength at the
# material's 40° (fracture.damaged: residual, so one failure does not cascade through
# the slope), and fissures as rough frictional joints, phi_j = 40° (a basic friction
# angle of about 30° plus about 10° of roughness), no cohesion (assumed: the paper's
# fissures are frictionless bands, but with those, and with smooth 30° joints, the
# long fissures that dip 45° cut out blocks that slide under their own weight, and
# the run ends unstable_at_start; README "Known gaps").
#
# Fissures: Q = 20/(509 x 486 m²) (condition C2) over the 509 x 486 m box, i.e.
# count = 20; dip normal(45°, 5°) (B3); length normal(fl, 2 m), the grid's fl.
#
# Resolution: spacing 6 m, about 4 500 solid particles (the paper used 140 824, i.e.
# about 1.3 m). Measured on condition A (2026-12-18, two cores, one run per core):
# 13 000-21 000 steps and 3-5 minutes a run (one run 64 000 steps, 15 minutes), the
# 40 runs in 88 minutes, all ok; of 452 levels one stopped at run.max_steps = 30 000.
# Halving the spacing costs about 8x (4x particles, 2x steps per relaxation).
name: paper-condition-a
seed: 2021
scene:
  kind: slope
  spacing: 6.0
  smoothing_ratio: 1.3
  polygon: [[0, 0], [509, 0], [509, 486], [310, 486], [280, 420], [220, 300], [140, 160], [60, 40], [0, 40]]
material:
  model: brittle
  density: 2600.0
  youngs_modulus: 1.0e10
  poisson_ratio: 0.25
  tensile_strength: 1.0e6
  cohesion: 3.0e6
  friction_angle: 40.0
gravity: 9.81
fracture: {coupling: pairwise, damaged: residual, nonlocal_length: 20.0}
heterogeneity:
  weibull_m: 10.0
  properties: [youngs_modulus, cohesion, tensile_strength]
  mean_is: mean
  correlation_length: 30.0  # m, a rock-mass field: above jointed rock's ~14 m representative volume, 5 spacings at 6 m (README, "Heterogeneity with a correlation length")
fissures:
  friction_angle: 40.0
  cohesion: 0.0  # assumed: the paper's fissures are open bands (see above)
  count: 20
  region: [[0, 0], [509, 486]]
  length: {normal: {mean: 20.0, sd: 2.0}}
  dip: {normal: {mean: 45.0, sd: 5.0}}
analysis:
  method: gravity_increase
  start: 1.0
  step: 0.25
  tolerance: 0.05
  max_factor: 5.0
  # A collapse is called once the crest has moved 0.002 H (0.89 m): stable levels of this
  # rock slope move at most 1.2 cm, its collapses pass 10 m, and the default 0.02 H (set
  # by soil slopes) costs a failing level sqrt(10) times the steps (README "Cost of a
  # safety factor").
  collapse_displacement: 0.002
  # Judged on the mechanism too (the inelastic displacement that 1% of the body's mass
  # exceeds), not the crest alone: at the paper's spacing (1.07 m) the level F = 3.0 fails
  # by a slab of the face below the crest while the crest moves 5 cm. At 6 m all 40 runs
  # give the same SF as by the crest alone (README "The paper's resolution").
  mechanism: judged
  # A level that has neither converged nor collapsed after 1 s of simulated time stops and
  # is judged by its last quarter second: failed if the judged displacement grew more than
  # 0.0001 H (4.5 cm) in it without slowing down, else stable. Simulated time, so the same
  # at every spacing (run.max_steps alone is 24 s at 6 m but 4.2 s at 1.07 m). At 1.07 m
  # the stable level F = 2.9375 creeps in place (its mechanism flat, the forces just above
  # the tolerance for thousands of steps) and the failing F = 3.0 grows 12 cm in its fourth
  # quarter second: both are told apart at 1 s, the SF in half the time (README "The
  # paper's resolution").
  creep_window: 1.0
  creep_displacement: 0.0001
numerics:
  artificial_stress: 0.0
  damping: adaptive
  equilibrium_tolerance: 1.0e-3
run:
  max_steps: 30000
design:
  grid: {fissures.length.normal.mean: [10.0, 20.0, 30.0, 40.0]}
  replicates: 10
