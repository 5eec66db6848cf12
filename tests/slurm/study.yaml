# The sweep tests/slurm/run.sh submits to a real SLURM: 6 small runs, a few seconds
# each, so that a task can be cancelled between its two runs.
#
# An 8 m high, 60 degree slope at 1 m spacing, Mohr-Coulomb rock mass cut by 3
# random fissures, gravity increase; 2 cohesions x 3 replicates.
name: slurm-test
seed: 3
scene:
  kind: slope
  height: 8.0
  angle: 60.0
  crest: 3.0
  toe: 3.0
  base: 3.0
  spacing: 1.0
material:
  model: mohr_coulomb
  density: 2500.0
  youngs_modulus: 1.0e9
  poisson_ratio: 0.25
  cohesion: 1.0e5
  friction_angle: 30.0
  dilation_angle: 0.0
gravity: 9.81
fissures:
  count: 3
  friction_angle: 30.0
  cohesion: 0.0
  length: {normal: {mean: 3.0, sd: 0.5}}
  dip: {normal: {mean: 45.0, sd: 10.0}}
analysis:
  method: gravity_increase
  start: 1.0
  step: 1.0
  tolerance: 0.25
  max_factor: 6.0
run:
  max_steps: 4000
design:
  grid: {material.cohesion: [5.0e4, 1.0e5]}
  replicates: 3
