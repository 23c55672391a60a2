# glint debug point_unread_varying.json --size 48x48 --frame 0 --pixel 4,9
set trace-commands on
print vTint
print gl_PointCoord
vertex 0
next
print vTint
quit
