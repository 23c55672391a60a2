# glint debug phong_wrong_view.html --size 64x64 --pixel 40,30
set trace-commands on
watch weights[1]
start
watch weights[2]
continue
print i
print weights
continue
print weights
continue
continue
reverse-continue
print i
print weights
reverse-continue
reverse-continue
info watchpoints
delete 1 2
watch Id
break 45
continue
watch Id
watch m.kd * dd
continue
continue
watch gl_FragColor
reverse-continue
reverse-continue
info breakpoints
watch
watch 1.0 +
