# Paper "best evade": drive the simulator's gap-seeking direction at full speed for a fixed time.
name: best_evade
duration_ms: 200   # how long to drive the best-gap heading, milliseconds
