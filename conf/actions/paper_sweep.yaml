# Paper section 4.2.2: every method class over durations 20..2000 ms, for the hierarchical learner.
name: paper_sweep
sweep:
  methods: [repel, noise, aggression, best_evade]
  duration_ms: [20, 100, 200, 300, 400, 500, 600, 700, 800, 900, 1000, 1200, 1400, 1600, 1800, 2000]
