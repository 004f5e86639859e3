# Paper section 4.3 relative direction: drive along the heading turned +90 degrees at full speed for a fixed time.
name: left
duration_ms: 500   # how long to drive, milliseconds (the paper's arbitrary 500)
