# Paper Figure 3: each method at its area-under-curve best parameter (section 4.2.1).
name: paper_auc
methods:
  - {name: original}
  - {name: best_evade, duration_ms: 200}
  - {name: repel, duration_ms: 200}
  - {name: noise, duration_ms: 500}
  - {name: aggression, duration_ms: 2000}
