# The reference's allocator (BucketbotManagerExample): first workable (letter, bucket) pair, no costs.
name: simple
reachable_roam_goals: false   # true: roam only to points a robot can reach (reference: anywhere on the map)
