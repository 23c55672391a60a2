# glint debug endless_loop.html --size 64x64 --pixel 40,30
set trace-commands on
info program
print i
reverse-next
print i
finish
