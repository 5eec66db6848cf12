# The paper's compression specimen (Sec. 3.4): 50 x 100 mm, Weibull m = 10,
# nu = 0.2, tensile strength 8 MPa, cohesion 2.5 MPa, friction 35 deg, E = 0.1 GPa as
# printed (a rock-like 10 GPa only rescales the strain axis). Heterogeneous, so the
# peak falls below the homogeneous 9.61 MPa and the curve drops after it.
name: paper-specimen
seed: 7
scene:
  kind: specimen
  width: 0.05
  height: 0.1
  spacing: 0.00125
  smoothing_ratio: 1.3
  strain_rate: 2.0
  confining_pressure: 0.0
  max_strain: 0.16
material:
  model: brittle
  density: 2500.0
  youngs_modulus: 1.0e8
  poisson_ratio: 0.2
  tensile_strength: 8.0e6
  cohesion: 2.5e6
  friction_angle: 35.0
gravity: 0.0
fracture: {coupling: pairwise, damaged: contact}
heterogeneity:
  weibull_m: 10.0
  properties: [youngs_modulus, cohesion, tensile_strength]
  mean_is: mean
  correlation_length: 0.0  # one draw per particle: the paper's model, to reproduce its specimen figures
numerics:
  artificial_stress: 0.0
  kernel_correction: true     # as validated on studies/validation/ucs_homogeneous.yaml
  damping: none
run:
  output_every: 100
  max_steps: 5000000
