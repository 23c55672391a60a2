# glint debug phong_wrong_view.html --size 64x64 --pixel 40,30
set trace-commands on
print $
break 63
run
print L
print N
print dot($1, $2)
print $
print $$
print $$3
print $1.x + $2.y
print $1 == L
print $9
print $$9
print $0
print $name
print weights
print $9[2] * 6.0
step
finish
print $ * 2.0
