# Paper Figure 6: motion in absolute directions for 500 ms.
name: absolute
methods:
  - {name: north, duration_ms: 500}
  - {name: east, duration_ms: 500}
  - {name: south, duration_ms: 500}
  - {name: west, duration_ms: 500}
