# Single-state Q-learning on the EI cost (paper section 3): Q(a) <- Q(a) + rho (EI - Q(a)).
name: stateless_q
rho: 0.5       # learning rate
epsilon: 0.1   # exploration probability
