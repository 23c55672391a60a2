# glint debug lighting_functions.html --size 64x64 --pixel 40,30
set trace-commands on
break 58
run
print lambert(N, L)
print diffuse == lambert(N, L)
print phong_specular(N, L, V, shininess)
print specular == phong_specular(N, L, V, shininess)
print lambert(N, L) * 2.0 + 1.0
print tint(tint(base_color, 0.5), lambert(normalize(N + L), L))
print lambert(vec3(0.0, 0.0, 1.0), L)
print shininess
print half_shininess
print shininess * 2.0
print base_color
print lights_seen
quad edge(diffuse)
print edge(diffuse) == fwidth(diffuse)
quad lambert(N, L)
print lambert(N)
print lambert(N, 1.0)
print main()
print nosuch(N)
print $2
start
print lambert(N, L)
print lambert(vec3(0.0, 0.0, 1.0), vec3(0.0, 0.0, 1.0))
print shininess
