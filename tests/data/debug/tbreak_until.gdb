# glint debug long_loop.html --size 64x64 --pixel 40,30
set trace-commands on
tbreak 34
run
info breakpoints
print i
next
next
next
print i
until
until
until
print i
print acc
start
until 35
print i
step
until 37
print i
start
advance 24
backtrace
until 99
tbreak wave if t > 0.5
continue
print t
info breakpoints
continue
advance
until
