# Example plugin "softmax_q": stateless Q on the EI cost, P(a) proportional to exp(-Q(a) / temperature).
name: softmax_q
rho: 0.5            # learning rate
temperature: 0.05   # EI units: an action worse by this much is e times less likely
