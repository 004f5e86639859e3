# The simulator's own evade behaviour (paper: original).
name: original
commit_s: 0.25   # blind evade drive after a conflict, seconds
