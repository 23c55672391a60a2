# glint debug phong_wrong_view.html --size 64x64 --pixel 40,30
set trace-commands on
start
next 3
print i
print weights
print weights[0]
print weights[1]
print weights[i]
print weights[0] + weights[1]
print weights[0] * 6.0
info locals
break 59 if weights[2] > 0.4
next
print weights
print gl_FragColor
continue
print gl_FragColor.a
