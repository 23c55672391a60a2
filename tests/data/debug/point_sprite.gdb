# glint debug ../check/points_domain.json --size 48x48 --frame 0 --pixel 4,9
set trace-commands on
run
print gl_PointCoord
print edge
vertex 1
vertex 0
print gl_PointSize
quit
