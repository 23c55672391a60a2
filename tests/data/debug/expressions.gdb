# glint debug phong_wrong_view.html --size 64x64 --pixel 40,30
set trace-commands on
print light_position
break 63
run
print L
print N.x + N.y * 2.0
print N.zyx
print normalize(L - V)
print dot(N, L)
print m
print m.ks
print weights
print weights[2]
print point_position
print gl_FragCoord.xy
print mat2(1.0, 2.0, 3.0, 4.0)
print length(N) > 0.5
print ivec2(3, 4) * 2
print -V
step
print R
next
print R
print reflect(-L, N)
display ds
display V
next
next
info display
undisplay 1
next
print nosuch + 1.0
print N +
print
print cameraPosition
print viewMatrix[3]
print gl_FrontFacing
print gl_FragCoord.z
