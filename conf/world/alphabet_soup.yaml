# The reference Alphabet Soup world (simpleexample, default alphabetsoup.config).
# Mirrors ei_framework.world.config.WorldConfig; keys and defaults must match (tests/world checks this).
# Lengths in map units, times in seconds, speeds in map units per second.

map_width: 200.0            # x extent
map_height: 300.0           # y extent
robot_radius: 4.0           # the reference's bucketbot_size is used as the radius
bucket_radius: 4.0
station_radius: 5.0         # also the service reach and the station inset from the map edge
tolerance: 2.5              # pickup reach; arrival threshold is tolerance / 3

n_letter_stations: 3        # left edge
n_word_stations: 7          # right edge
n_buckets: 68
bucket_capacity: 52         # letters per bucket
bundle_size: 4              # identical letters per bundle
initial_inventory: 0.8      # fraction of total capacity stocked at start (707 bundles)
number_of_words: 10         # backlog of waiting words
word_station_capacity: 7    # words per word station
letter_station_capacity: 7  # bundles per letter station

bucket_to_letter_time: 2.0        # s, per letter at a word station
word_completion_time: 5.0         # s, station block after a word completes
letter_to_bucket_time: 3.0        # s, per bundle at a letter station
bucket_pickup_setdown_time: 0.5   # s
collision_penalty_time: 0.5       # s, freeze after a rejected move

max_velocity: 50.0
max_acceleration: 100.0

# Zipf-like 1/k over 16 colours, as rounded in the reference (sums to 1.001).
colour_probabilities: [0.296, 0.148, 0.099, 0.074, 0.059, 0.049, 0.042, 0.037,
                       0.033, 0.030, 0.027, 0.025, 0.023, 0.021, 0.020, 0.018]

# Quirk switches: the defaults reproduce the reference, the other value is the clean behaviour.
storage_registers_one_empty_cell: true      # reference bug: only one empty storage cell is registered
normalise_colour_probabilities: false       # true rescales the colour table to sum to exactly 1
release_robot_on_unservable_request: false  # true reports refused station requests so robots can leave

# Interaction switches (paper section 4.4).
gothru: false           # robots neither block nor perceive each other; buckets still collide
no_interaction: false   # nothing interacts (robots and buckets pass through everything but walls)

# Which world: storage_grid (this one, the simple example) or waypoints (the greedy world, world=greedy).
layout: storage_grid
