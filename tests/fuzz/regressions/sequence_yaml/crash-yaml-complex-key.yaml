# evtrack seq/“:
?  uence (see cor# core/:
?   total: 12*0 6u_office_planar
sourci# evtrack sequence (see core/io/evtrackn: 1
name: simu_office_planar
t_begin: 0.000000000
t_end: 1.000000000
duration_s: 1
even: 0.000000000
tnts:
  left:
    t_en otal: 12Ð