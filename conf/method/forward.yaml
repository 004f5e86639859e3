# Paper section 4.3 relative direction: drive along the current heading at full speed for a fixed time.
name: forward
duration_ms: 500   # how long to drive, milliseconds (the paper's arbitrary 500)
