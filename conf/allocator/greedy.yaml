# Each idle robot takes the delivery with the least estimated time (distance / top speed + station queue).
name: greedy
replenish_threshold_s: 6.0   # take a letter-station refill trip estimated at most this long (s)
use_carried_bucket: true     # deliver with the bucket already carried instead of storing it first
roam_distance: 20.0          # idle robots move to a random point within this distance (map units)
