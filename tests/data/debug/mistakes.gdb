# glint debug phong_wrong_view.html --size 64x64 --pixel 40,30
set trace-commands on
help
help break
help frobnicate
frobnicate
wach Id
contnue
re
step
continue
finish
bt
p
print 1.0 +
info nonsense
info
break
break 9999
break nosuch
break 59 if nosuch > 0.0
delete 7
display N.x
start
finish
delete
info breakpoints
set pagination off
set var
set var = 1.0
help watch
help set
# a comment line does nothing
quit
print 1.0
