"""The give-backs of the allocator view (requeue, give back, release) on the simple world's state."""

from __future__ import annotations

from ei_framework.sim.simulation import Simulation
from tests.sim.simkit import make_spec


def state():
    sim = Simulation(make_spec(robots=2, duration_s=1.0, window_s=1.0))
    sim.state.warehouse.settle()  # the words and bundles of the managers' first round
    assert len(sim.state.word_manager.open_requests) >= 2
    return sim.state


def test_a_requeued_request_moves_to_the_end_unclaimed():
    view = state()
    before = view.word_manager.open_requests
    assert view.requeue_request(0) == before[0]
    assert view.word_manager.open_requests == [*before[1:], before[0]]


def test_a_claimed_request_and_bundle_are_given_back_at_the_end():
    view = state()
    bucket = view.idle_stored_buckets()[0]
    task = view.claim_delivery(bucket, 0)
    view.give_back_request(task.request)
    assert view.word_manager.open_requests[-1] == task.request
    view.release_bucket(bucket)
    assert not view.bucket_busy[bucket]
    assert view.idle_stored_buckets_by_release()[-1] == bucket  # at the back of the idle order
    assert len(view.letter_manager.available) >= 2
    fetch = view.claim_bundle(bucket, 0)
    view.give_back_bundle(fetch.bundle)
    assert view.letter_manager.available[-1] == fetch.bundle


def test_releasing_a_spot_frees_the_one_its_bucket_holds():
    view = state()
    assert view.storage.spot_of(5) == 5  # bucket i starts in cell i
    assert view.release_spot(5) == 5
    assert view.storage.free_spots()[-1] == 5 and view.storage.spot_of(5) is None
