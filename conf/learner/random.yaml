# A uniformly random action at every conflict (the paper's "random" line).
name: random
