# Paper section 4.3 absolute direction: drive +x (east) at full speed for a fixed time.
name: east
duration_ms: 500   # how long to drive, milliseconds (the paper's arbitrary 500)
