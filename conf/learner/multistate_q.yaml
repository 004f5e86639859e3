# Q-learning over states (paper section 4.3); choose the state features with state=[position,heading,task].
name: multistate_q
rho: 0.5
epsilon: 0.1
gamma: 0.7     # discount
