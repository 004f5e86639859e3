# Paper Figure 7: motion in directions relative to the heading for 500 ms.
name: relative
methods:
  - {name: left, duration_ms: 500}
  - {name: right, duration_ms: 500}
  - {name: forward, duration_ms: 500}
  - {name: back, duration_ms: 500}
