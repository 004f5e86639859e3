# Paper "aggression" (Vaughan et al., random): against a robot, the more aggressive (fresh uniform draw per
# conflict; ties go to the lower robot index) proceeds with its task, the other backs away; against buckets,
# walls or when blocked, back away.
name: aggression
duration_ms: 200   # how long to proceed or back away, milliseconds
