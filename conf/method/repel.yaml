# Paper "repel" (Rosenfeld et al.): back away, opposite to the current heading, for a fixed time.
name: repel
duration_ms: 200   # how long to back away, milliseconds
