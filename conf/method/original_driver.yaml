# The original method with the greedy driver's conflict commitment (docs/greedy-world.md sections 5 and 10):
# t_c = (sqrt(2 a r + v^2) - v) / (2 a) with a = 100, r = 4, v = 50, i.e. (sqrt(3300) - 50) / 200 s, half
# the time a robot at top speed takes to cover one radius while accelerating. world=greedy selects it;
# method=original gives the simple example's 0.25 s, and any other method=... works as in that world.
name: original
commit_s: 0.0372281323269
