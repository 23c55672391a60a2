# glint debug ../../../samples/w06_task2_phong.html#phong.vert,phong_phong.frag --size 64x64 --pixel 40,30
set trace-commands on
set var ka = 0.5
break 72
run
print ka
print ka = 5.0
next
print Ia
reverse-step
print ka
next
print ka
set var ds = 1.0
set variable Is = 2.0
print Is
set var R.y = 0.0
print R
set var R.xx = vec2(1.0)
set var R.q = 1.0
set var kd = 1
set var kd = ks * 2
set var kd.x = 1.0
set var light_position = vec3(1.0)
set var point_position.x = 1.0
set var gl_FragCoord.x = 1.0
set var nosuch = 1.0
set var $1 = 2.0
set var 1.0 = 2.0
print kd += 0.25
reverse-step
reverse-step
set var kd = 0.0
next
print Id
continue
print gl_FragColor
set var gl_FragColor = vec4(1.0)
vertex 0
next 2
set var point_position = vec4(0.0, 0.0, -2.0, 1.0)
print gl_Position
set trace-commands off
