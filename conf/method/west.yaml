# Paper section 4.3 absolute direction: drive -x (west) at full speed for a fixed time.
name: west
duration_ms: 500   # how long to drive, milliseconds (the paper's arbitrary 500)
