# Paper Figure 4: the area-under-curve set with the worse best evade of 2000 ms.
name: paper_auc_be2000
methods:
  - {name: original}
  - {name: best_evade, duration_ms: 2000}
  - {name: repel, duration_ms: 200}
  - {name: noise, duration_ms: 500}
  - {name: aggression, duration_ms: 2000}
