"""The reference's allocator, BucketbotManagerExample (alphabet-soup reference, section 6).

It has no notion of distance or cost: the first workable (letter, bucket) pair in bucket-array order
wins. That is what the paper's experiments ran with, so it is the default.
"""

from __future__ import annotations

from dataclasses import dataclass

from ei_framework.api import TaskAllocator, register_allocator
from ei_framework.sim.tasks import Task


@register_allocator("simple")
class SimpleAllocator(TaskAllocator):
    """Store a carried bucket; else deliver the first requested letter; else replenish; else roam."""

    @dataclass(frozen=True)
    class Params:
        """The reference allocator has no parameters: every rule of it is the reference's."""

    def _roam(self) -> Task:
        return self.warehouse.roam(self.rng)

    def next_task(self, robot: int) -> Task:
        """Try the reference's four options in order."""
        state = self.warehouse
        if state.carried_bucket(robot) >= 0:
            store = state.claim_oldest_spot(robot)
            # With one more spot than buckets a free spot always exists; roaming keeps the robot busy
            # (and the bucket with it) in a world configured otherwise.
            return store if store is not None else self._roam()
        words = state.warehouse.word_manager
        inventory = state.warehouse.inventory
        # The two scans use different orders because the reference's do: deliveries walk its inventory
        # list, built in bucket-array order; refills walk its idle-bucket set, in the order buckets were
        # last stored. With every request claimed (common in a crowded warehouse) the first cannot succeed.
        if words.has_open_requests:
            for bucket in state.idle_stored_buckets():
                for letter in inventory.letters_in(bucket):
                    request = words.first_request_for(letter)
                    if request >= 0:
                        return state.claim_delivery(bucket, request)
        if state.warehouse.letter_manager.available:
            bundle_letters = state.config.bundle_size
            for bucket in state.idle_stored_buckets_by_release():
                if inventory.has_room_for(bucket, bundle_letters):
                    return state.claim_bundle(bucket, 0)
        return self._roam()
