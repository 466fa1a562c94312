# evtrack sequence (see core/io/evtrack_format.h)
format: evtrack
version: 1
name: simu_office_planar
t_begin: 0.000000000
t_end: 1.000000000
duration_s: 1
events:
  left:
    total: 1200
    positive: 600
    negative: 600
  right:
    total: 1100
    positive: 500
    negative: 600
source:
  simulator: {sequence: simu_office_planar, seed: 1, duration_s: 1}
