# glint debug endless_vertex.html --size 64x64 --vertex-index 0 --step-budget 600
set trace-commands on
print i
print t
print t + step_size == t
reverse-step
reverse-step
info locals
