# Paper section 4.3 absolute direction: drive -y (south) at full speed for a fixed time.
name: south
duration_ms: 500   # how long to drive, milliseconds (the paper's arbitrary 500)
