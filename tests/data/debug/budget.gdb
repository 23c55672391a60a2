# glint debug endless_loop.html --size 64x64 --pixel 40,30 --step-budget 2000
set trace-commands on
info program
print i
print glow
backtrace
reverse-step
print i
reverse-next
reverse-next
print i
print glow
step
continue
set var glow = 1.0
break 31 if i == 3
reverse-continue
print i
print glow
print ripple(float(i))
next
print glow
continue
delete
run
info program
