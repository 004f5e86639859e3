"""The reference's allocator, BucketbotManagerExample (alphabet-soup reference, section 6).

It has no notion of distance or cost: the first workable (letter, bucket) pair in bucket-array order
wins. That is what the paper's experiments ran with, so it is the default.
"""

from __future__ import annotations

from dataclasses import dataclass

from ei_framework.api import Task, TaskAllocator, register_allocator


@register_allocator("simple")
class SimpleAllocator(TaskAllocator):
    """Store a carried bucket; else deliver the first requested letter; else replenish; else roam."""

    @dataclass(frozen=True)
    class Params:
        """The reference allocator has no parameters: every rule of it is the reference's."""

    def _roam(self) -> Task:
        return self.view.roam(self.rng)

    def next_task(self, robot: int) -> Task:
        """Try the reference's four options in order."""
        view = self.view
        if view.carried_bucket(robot) >= 0:
            store = view.claim_oldest_spot(robot)
            # With one more spot than buckets a free spot always exists; roaming keeps the robot busy
            # (and the bucket with it) in a world configured otherwise.
            return store if store is not None else self._roam()
        words = view.word_manager
        inventory = view.inventory
        # The two scans use different orders because the reference's do: deliveries walk its inventory
        # list, built in bucket-array order; refills walk its idle-bucket set, in the order buckets were
        # last stored. With every request claimed (common in a crowded warehouse) the first cannot succeed.
        if words.has_open_requests:
            for bucket in view.idle_stored_buckets():
                for letter in inventory.letters_in(bucket):
                    request = words.first_request_for(letter)
                    if request >= 0:
                        return view.claim_delivery(bucket, request)
        if view.letter_manager.available:
            bundle_letters = view.config.bundle_size
            for bucket in view.idle_stored_buckets_by_release():
                if inventory.has_room_for(bucket, bundle_letters):
                    return view.claim_bundle(bucket, 0)
        return self._roam()
