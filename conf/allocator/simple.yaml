# The reference's allocator (BucketbotManagerExample): first workable (letter, bucket) pair, no costs.
name: simple
