# Paper Figure 2: the five base methods, time-based ones at an arbitrary 20 ms.
name: paper_base
methods:
  - {name: original}
  - {name: best_evade, duration_ms: 20}
  - {name: repel, duration_ms: 20}
  - {name: noise, duration_ms: 20}
  - {name: aggression, duration_ms: 20}
