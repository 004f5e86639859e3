# Method class and, per class, its parameter, both learnt with EI (paper section 4.2.2).
name: hierarchical_q
rho: 0.5
epsilon: 0.1
