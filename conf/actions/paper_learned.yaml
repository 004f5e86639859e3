# Paper Figure 5: parameters fixed at what hierarchical learning converged to (section 4.2.2).
name: paper_learned
methods:
  - {name: repel, duration_ms: 700}
  - {name: noise, duration_ms: 540}
  - {name: aggression, duration_ms: 500}
  - {name: best_evade, duration_ms: 600}
