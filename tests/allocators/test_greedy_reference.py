"""The greedy_reference allocator on hand-made scenes: every rule of docs/greedy-world.md sections 8.2-8.7.

Defaults of the world: robot radius r = 4, top speed v = 50, pickup and setdown h = 0.5 s each, word
transfer 2 s, letter transfer 3 s, bundle 4 letters, bucket capacity 52. A word station's queue estimate is
((2 + 5 * 2r) / v) k^2 = 0.84 k^2 s, a letter station's ((3 + 40) / 50) k^2 = 0.86 k^2 s, k the robots whose
current waypoint is the station centre. Distances are straight lines; d/50 is the time of a leg of d.
"""

from __future__ import annotations

import numpy as np
import pytest

from ei_framework.api import AvailableBundle, DeliverLetter, FetchBundle, OpenRequest, Roam, StoreBucket
from tests.allocators.greedy_scene import FakeView, Scene, allocator_for, letter

# ---------------------------------------------------------------------------------------------------------
# Section 8.3: delivery


def two_buckets() -> FakeView:
    """Robot at (95, 100); bucket 0 on (145, 150), bucket 1 on (95, 150); word station 0 at (195, 150)."""
    view = FakeView(Scene(robots=[(95, 100)], spots=[(145, 150), (95, 150)], buckets=[0, 1]))
    view.stock(0, "a")
    view.stock(1, "a")
    view.set_requests(view.request("a"))
    return view


def test_an_empty_robot_takes_the_idle_bucket_with_the_least_total():
    # bucket 0: pickup 0.5 + robot leg hypot(50, 50)/50 = 1.41421 + max(50/50, 0) = 2.91421
    # bucket 1: pickup 0.5 + robot leg 50/50 = 1.0 + max(100/50, 0) = 3.5
    view = two_buckets()
    task = allocator_for(view).next_task(0)
    assert task == DeliverLetter(0, view.request("a"))
    assert view.claims == [("delivery", 0, view.request("a"))]
    assert view.idle == [1] and view.word_manager.items == []


@pytest.mark.parametrize(("robots_at_centre", "bucket"), [(0, 0), (1, 0), (2, 1)])
def test_the_word_station_queue_is_the_worse_of_leg_and_queue(robots_at_centre, bucket):
    # k = 1: queue 0.84, below both legs, so nothing changes.
    # k = 2: queue 0.84 * 4 = 3.36 tops both legs: bucket 0: 0.5 + 1.41421 + 3.36 = 5.27421,
    # bucket 1: 0.5 + 1.0 + 3.36 = 4.86, so the bucket nearer the robot wins.
    view = two_buckets()
    view.robots_at[view.word_station_waypoint(0)] = robots_at_centre
    assert allocator_for(view).next_task(0).bucket == bucket


@pytest.mark.parametrize(("station_leg", "bucket"), [(165.0, 1), (170.0, 0)])
def test_the_queue_grows_with_the_square_of_the_robots_at_the_centre(station_leg, bucket):
    # Robot at (100, 100), bucket 0 on (100, 150) for station 0 at (150, 150), bucket 1 on (100, 50) for
    # station 1 at station_leg from it: both fetches are 0.5 + 50/50 = 1.5. With 2 robots at station 0's
    # centre bucket 0 scores max(50/50, 0.84 * 2^2 = 3.36); bucket 1 scores station_leg / 50 = 3.3 or 3.4.
    # (A queue linear in k, 1.68, would make bucket 0 win both.)
    view = FakeView(
        Scene(
            robots=[(100, 100)],
            spots=[(100, 150), (100, 50)],
            buckets=[0, 1],
            word_stations=[(150, 150), (100 + station_leg, 50)],
        )
    )
    view.stock(0, "a")
    view.stock(1, "b")
    view.set_requests(view.request("a", 0), view.request("b", 1))
    view.robots_at[view.word_station_waypoint(0)] = 2
    assert allocator_for(view).next_task(0).bucket == bucket


def test_a_bucket_takes_its_best_request_not_the_first():
    # Bucket 0 on (145, 150) holds a and b. a is wanted at station 1 (195, 250): hypot(50, 100)/50 = 2.23607;
    # b at station 0 (195, 150): 50/50 = 1.0. The second request wins.
    view = FakeView(
        Scene(
            robots=[(95, 100)],
            spots=[(145, 150)],
            buckets=[0],
            word_stations=[(195, 150), (195, 250)],
        )
    )
    view.stock(0, "a", "b")
    view.set_requests(view.request("a", 1), view.request("b", 0))
    assert allocator_for(view).next_task(0) == DeliverLetter(0, view.request("b", 0))
    assert view.word_manager.items == [view.request("a", 1)]


@pytest.mark.parametrize("first", ["a", "b"])
def test_equal_requests_go_to_the_first_in_list_order(first):
    # Both requests are for station 0: both score max(50/50, 0) = 1.0.
    view = two_buckets()
    view.stock(0, "b")
    view.stock(1, "b")
    second = "b" if first == "a" else "a"
    view.set_requests(view.request(first), view.request(second))
    assert allocator_for(view).next_task(0).request == view.request(first)


@pytest.mark.parametrize("idle", [[1, 0], [0, 1]])
def test_equal_buckets_go_to_the_longest_idle(idle):
    # Robot at (95, 150), buckets on (145, 125) and (145, 175), mirror images about the line y = 150 that
    # holds the robot and station 0: 0.5 + hypot(50, 25)/50 + max(hypot(50, 25)/50, 0) for both.
    view = FakeView(Scene(robots=[(95, 150)], spots=[(145, 125), (145, 175)], buckets=[0, 1], idle=idle))
    view.stock(0, "a")
    view.stock(1, "a")
    view.set_requests(view.request("a"))
    assert allocator_for(view).next_task(0).bucket == idle[0]


def test_a_letter_matches_only_in_character_and_colour():
    # The request is for an a of colour 1: bucket 0 (the better one) holds only a of colour 0.
    view = two_buckets()
    blue_a = letter("a") + 1
    view.inventory.add(1, blue_a, 4)
    view.set_requests(OpenRequest(blue_a, 0))
    assert allocator_for(view).next_task(0) == DeliverLetter(1, OpenRequest(blue_a, 0))


def test_with_no_match_an_empty_robot_rotates_the_head_request_and_moves_away():
    # No bucket holds x or y: the head request is taken anyway with no bucket, given back at the end, and
    # the delivery fails; with no bundle either, the robot makes a random small move.
    view = two_buckets()
    view.set_requests(view.request("x"), view.request("y"))
    allocator = allocator_for(view)
    assert isinstance(allocator.next_task(0), Roam)
    assert view.word_manager.items == [view.request("y"), view.request("x")]
    assert isinstance(allocator.next_task(0), Roam)
    assert view.word_manager.items == [view.request("x"), view.request("y")]
    assert view.claims == [] and view.idle == [0, 1]
    assert allocator.in_deliver_mode(0)


def carrying(station_1: tuple[float, float] = (195.0, 250.0)) -> FakeView:
    """Robot 0 at (145, 200) on aisle waypoint 0, carrying bucket 2 (its spot 2 (95, 150) freed at the
    pickup); bucket 0 on spot 0 (145, 150), bucket 1 on spot 3 (20, 20); spot 1 (145, 175) free. Word
    stations at (195, 150) and ``station_1``."""
    view = FakeView(
        Scene(
            robots=[(145, 200)],
            spots=[(145, 150), (145, 175), (95, 150), (20, 20)],
            buckets=[0, 3, 2],
            word_stations=[(195, 150), station_1],
            aisles=[(145, 200)],
        )
    )
    view.give(0, 2)
    view.current[0] = view.aisle(0)
    return view


def test_the_carried_bucket_is_scored_from_the_current_waypoint_with_no_handling():
    # Carried bucket 2 (a), from (145, 200) to station 0: max(hypot(50, 50)/50, 0) = 1.41421.
    # Bucket 0 (a), with the carried one stored on the way: base 2h = 1.0, plus the best detour over the
    # free spots 1 (145, 175) and 2 (95, 150): 2h + robot leg + spot-to-bucket leg = 1.0 + 0.5 + 0.5 = 2.0
    # (spot 1) or 1.0 + 1.41421 + 1.0 (spot 2), plus its score 50/50 = 1.0: 4.0. The carried bucket wins.
    view = carrying()
    view.stock(2, "a")
    view.stock(0, "a")
    view.set_requests(view.request("a"))
    assert allocator_for(view).next_task(0) == DeliverLetter(2, view.request("a"))
    assert view.claims == [("carried delivery", 0, view.request("a"))]
    assert view.idle == [0, 1]


@pytest.mark.parametrize(("station_y", "carried_wins"), [(1.0, True), (0.0, True), (-1.0, False)])
def test_storing_on_the_way_counts_two_seconds_of_handling(station_y, carried_wins):
    # The carried bucket's letter b is wanted at station 1 (145, station_y), 199, 200 or 201 from the
    # current waypoint (145, 200): 3.98, 4.0 or 4.02 s. Bucket 0's total is 4.0 exactly (see above), with
    # 2 s of handling: set-down and pickup each counted twice. A tie goes to the carried bucket, the first
    # candidate; counting the handling once (3.0 s) would make bucket 0 win all three.
    view = carrying(station_1=(145.0, station_y))
    view.stock(2, "b")
    view.stock(0, "a")
    view.set_requests(view.request("b", 1), view.request("a", 0))
    task = allocator_for(view).next_task(0)
    if carried_wins:
        assert task == DeliverLetter(2, view.request("b", 1))
    else:
        assert task == StoreBucket(2, 1)  # at spot 1, the detour chosen in bucket 0's estimate


def test_a_carrying_robot_whose_best_is_another_bucket_stores_first_and_gives_the_request_back():
    # The carried bucket holds nothing requested, so bucket 0 (total 4.0 above) wins: the robot stores
    # its bucket at spot 1, the spot of the estimate, gives request a (index 0) back at the end, and claims
    # bucket 0 only at its next request.
    view = carrying()
    view.stock(2, "c")
    view.stock(0, "a")
    view.set_requests(view.request("a"), view.request("q"))
    allocator = allocator_for(view)
    assert allocator.next_task(0) == StoreBucket(2, 1)
    assert view.word_manager.items == [view.request("q"), view.request("a")]
    assert 0 in view.idle and view.storage.spot_of(2) == 1
    assert allocator.in_deliver_mode(0)


def test_without_a_current_waypoint_the_carried_bucket_is_no_candidate():
    # As the first carrying test, but with no current waypoint: only bucket 0 is a candidate.
    view = carrying()
    view.current[0] = None
    view.stock(2, "a")
    view.stock(0, "a")
    view.set_requests(view.request("a"))
    assert allocator_for(view).next_task(0) == StoreBucket(2, 1)


def detour_scene() -> FakeView:
    """Robot at (95, 200) carrying bucket 1; bucket 0 on spot 0 (145, 150); free spots 1 (70, 200) and
    2 (120, 175), and spot 3 (20, 20) freed by bucket 1's pickup."""
    view = FakeView(
        Scene(robots=[(95, 200)], spots=[(145, 150), (70, 200), (120, 175), (20, 20)], buckets=[0, 3])
    )
    view.give(0, 1)
    return view


def test_the_store_on_the_way_goes_to_the_detour_spot_not_the_closest():
    # Detours to bucket 0 (145, 150): via spot 1: 1.0 + 25/50 + hypot(75, 50)/50 = 3.30278; via spot 2:
    # 1.0 + hypot(25, 25)/50 * 2 = 2.41421; via spot 3: 1.0 + hypot(75, 180)/50 + hypot(125, 130)/50 > 5.
    # Spot 2 wins, although spot 1 is closer to the robot (25 against 35.36).
    view = detour_scene()
    view.stock(0, "a")
    view.set_requests(view.request("a"))
    assert allocator_for(view).next_task(0) == StoreBucket(1, 2)


def test_with_no_match_a_carrying_robot_stores_at_the_closest_spot_and_rotates_the_head():
    view = detour_scene()
    view.stock(0, "a")
    view.set_requests(view.request("x"), view.request("y"))
    assert allocator_for(view).next_task(0) == StoreBucket(1, 1)  # spot 1 is 25 from the robot
    assert view.word_manager.items == [view.request("y"), view.request("x")]


# ---------------------------------------------------------------------------------------------------------
# Section 8.4: letter-station trip


def letter_scene(robots_at_ls0: int = 0) -> FakeView:
    """Robot at (95, 200); letter stations at (5, 150) and (5, 50); buckets 0, 1, 2 on (45, 150),
    (95, 150), (95, 250); spot 3 (20, 280) free."""
    view = FakeView(
        Scene(
            robots=[(95, 200)],
            spots=[(45, 150), (95, 150), (95, 250), (20, 280)],
            buckets=[0, 1, 2],
            letter_stations=[(5, 150), (5, 50)],
            aisles=[(45, 190)],
        )
    )
    view.robots_at[view.letter_station_waypoint(0)] = robots_at_ls0
    return view


def bundle(character: str, station: int) -> AvailableBundle:
    return AvailableBundle(letter(character), station)


def test_an_empty_robot_takes_the_bucket_and_bundle_with_the_least_total():
    # No handling time. Bucket 0: hypot(50, 50)/50 = 1.41421 + max(40/50, 0) = 2.21421; bucket 1:
    # 50/50 + 90/50 = 2.8; bucket 2: 50/50 + hypot(90, 100)/50 = 3.69072. Bucket 0.
    view = letter_scene()
    view.set_bundles(bundle("a", 0))
    assert allocator_for(view).next_task(0) == FetchBundle(0, bundle("a", 0))
    assert view.letter_manager.items == [] and view.idle == [1, 2]


@pytest.mark.parametrize(("robots", "expected"), [(0, (0, bundle("b", 0))), (2, (0, bundle("a", 1)))])
def test_bucket_and_bundle_pairs_with_the_letter_station_queue(robots, expected):
    # Bundles a at station 1 (5, 50), b at station 0 (5, 150). Bucket 0 (45, 150): to station 1
    # hypot(40, 100)/50 = 2.15407, to station 0 0.8. With no queue (bucket 0, b) wins: 1.41421 + 0.8.
    # With 2 robots at station 0's centre its queue is 0.86 * 4 = 3.44: (0, a) = 1.41421 + 2.15407 =
    # 3.56828 beats (0, b) = 4.85421, (1, a) = 1.0 + 2.69072, (1, b) = (2, b) = 1.0 + 3.44, (2, a) = 5.38634.
    view = letter_scene(robots)
    view.set_bundles(bundle("a", 1), bundle("b", 0))
    task = allocator_for(view).next_task(0)
    assert (task.bucket, task.bundle) == expected


@pytest.mark.parametrize(("load", "bucket"), [(48, 0), (49, 1)])
def test_a_bucket_needs_room_for_the_whole_bundle(load, bucket):
    # 48 + 4 = 52 fits the capacity; 49 + 4 does not, so bucket 0 is skipped and bucket 1 (2.8) wins.
    view = letter_scene()
    view.fill(0, load)
    view.set_bundles(bundle("a", 0))
    assert allocator_for(view).next_task(0).bucket == bucket


def test_with_every_bucket_full_the_trip_fails_and_nothing_is_taken():
    view = letter_scene()
    for b in range(3):
        view.fill(b, 49)
    view.set_bundles(bundle("a", 0))
    assert isinstance(allocator_for(view).next_task(0), Roam)
    assert view.letter_manager.items == [bundle("a", 0)] and view.claims == []


@pytest.mark.parametrize(("robots", "on_waypoint", "index"), [(0, True, 1), (2, True, 0), (2, False, 1)])
def test_a_carried_bucket_with_room_takes_the_bundle_best_from_the_current_waypoint(
    robots, on_waypoint, index
):
    # Current waypoint (45, 190): to station 0 hypot(40, 40)/50 = 1.13137, to station 1 hypot(40, 140)/50 =
    # 2.91204. With 2 robots at station 0: max(1.13137, 3.44) = 3.44 > 2.91204, so station 1.
    # With no current waypoint (the reference would fail) the legs start at the robot's centre (95, 200):
    # station 1 is hypot(90, 150)/50 = 3.49857 > 3.44, so station 0 again.
    view = letter_scene(robots)
    view.give(0, 2)
    view.current[0] = view.aisle(0) if on_waypoint else None
    bundles = [bundle("a", 1), bundle("b", 0)]
    view.set_bundles(*bundles)
    assert allocator_for(view).next_task(0) == FetchBundle(2, bundles[index])
    assert view.claims == [("carried bundle", 0, bundles[index])]


def test_a_full_carried_bucket_is_stored_and_that_counts_as_a_trip():
    # Deliver mode, no request: the letter-station trip is tried; the carried bucket has no room (49 + 4 >
    # 52), so it is stored at the closest free spot and the mode switches to pickup, as the reference's
    # agents do (the store "succeeds").
    view = letter_scene()
    view.give(0, 2)  # spot 2 (95, 250) is free again: 50 from the robot, spot 3 (20, 280) 109.7
    view.fill(2, 49)
    view.set_bundles(bundle("a", 0))
    allocator = allocator_for(view)
    assert allocator.next_task(0) == StoreBucket(2, 2)
    assert not allocator.in_deliver_mode(0)
    assert view.letter_manager.items == [bundle("a", 0)]


# ---------------------------------------------------------------------------------------------------------
# Section 8.2: modes


def mode_scene() -> FakeView:
    """Two robots at (95, 200); bucket 0 empty on (45, 150); buckets 1 and 2 hold a, on (145, 150) and
    (145, 250)."""
    view = FakeView(
        Scene(robots=[(95, 200), (95, 200)], spots=[(45, 150), (145, 150), (145, 250)], buckets=[0, 1, 2])
    )
    view.stock(1, "a")
    view.stock(2, "a")
    return view


def test_modes_prefer_their_kind_and_switch_on_a_success_of_the_other():
    view = mode_scene()
    allocator = allocator_for(view)
    assert allocator.in_deliver_mode(0) and allocator.in_deliver_mode(1)
    # Deliver mode, only a bundle: the letter trip succeeds (bucket 0: hypot(50, 50)/50 + 40/50 = 2.21421
    # against 4.21421 and 4.85514) and robot 0 switches to pickup mode; robot 1's mode is its own.
    view.set_bundles(bundle("c", 0))
    assert allocator.next_task(0) == FetchBundle(0, bundle("c", 0))
    assert not allocator.in_deliver_mode(0) and allocator.in_deliver_mode(1)
    # Pickup mode with both kinds of work: the letter trip first (bucket 1, 4.21421); the mode stays.
    view.set_requests(view.request("a"))
    view.set_bundles(bundle("d", 0))
    assert allocator.next_task(0) == FetchBundle(1, bundle("d", 0))
    assert not allocator.in_deliver_mode(0)
    # Pickup mode, only a request: the delivery succeeds and the mode switches back.
    assert allocator.next_task(0) == DeliverLetter(2, view.request("a"))
    assert allocator.in_deliver_mode(0) and allocator.in_deliver_mode(1)


def test_with_nothing_to_do_the_mode_is_kept():
    view = mode_scene()
    allocator = allocator_for(view)
    assert isinstance(allocator.next_task(0), Roam)
    assert allocator.in_deliver_mode(0)
    view.set_bundles(bundle("c", 0))
    assert isinstance(allocator.next_task(0), FetchBundle)  # now in pickup mode
    view.set_bundles()
    assert isinstance(allocator.next_task(0), Roam)
    assert not allocator.in_deliver_mode(0)


# ---------------------------------------------------------------------------------------------------------
# Sections 8.5 and 8.6: storing and random small moves


@pytest.mark.parametrize(
    ("start", "clamped"),
    [
        ((100.0, 150.0), (None, None)),  # inside the margins: x + 8 (u1 - 0.5), y + 8 (u2 - 0.5)
        ((5.0, 150.0), (32.0, None)),  # x in [1, 9) is raised to 8r = 32
        ((195.0, 295.0), (168.0, 268.0)),  # lowered to W - 8r and H - 8r
    ],
)
def test_an_idle_empty_robot_moves_a_little_and_keeps_off_the_edges(start, clamped):
    view = FakeView(Scene(robots=[start], spots=[(145, 150)], buckets=[0]))
    u1, u2 = np.random.default_rng(7).random(2)  # the allocator's own draws: x first, then y
    x = start[0] + 8 * (u1 - 0.5) if clamped[0] is None else clamped[0]
    y = start[1] + 8 * (u2 - 0.5) if clamped[1] is None else clamped[1]
    task = allocator_for(view, seed=7).next_task(0)
    assert isinstance(task, Roam)
    assert (task.x, task.y) == pytest.approx((x, y), abs=1e-12)


def test_the_small_move_amplitude_and_margin_are_parameters():
    view = FakeView(Scene(robots=[(100.0, 150.0)], spots=[(145, 150)], buckets=[0]))
    u1, u2 = np.random.default_rng(3).random(2)
    task = allocator_for(view, seed=3, random_move_robot_radii=2.0).next_task(0)
    assert (task.x, task.y) == pytest.approx((100 + 16 * (u1 - 0.5), 150 + 16 * (u2 - 0.5)))
    # A margin of 40r = 160 leaves no room on a 200 x 300 map: raised to 160, then lowered to W - 160 = 40
    # and H - 160 = 140, so the far bound wins, as in the reference.
    wide = allocator_for(view, seed=3, random_move_margin_robot_radii=40.0).next_task(0)
    assert (wide.x, wide.y) == (40.0, 140.0)


@pytest.mark.parametrize(("spot_1", "spot_2"), [((100, 125), (125, 100)), ((125, 100), (100, 125))])
def test_an_idle_carrying_robot_stores_at_the_closest_free_spot_first_in_spot_order(spot_1, spot_2):
    # Robot at (100, 100): free spots 1 and 2 are both 25 away; the first in spot order wins.
    view = FakeView(Scene(robots=[(100, 100)], spots=[(20, 20), spot_1, spot_2, (180, 280)], buckets=[0, 3]))
    view.give(0, 1)  # spot 3 is free again, 206 away
    assert allocator_for(view).next_task(0) == StoreBucket(1, 1)
    assert view.storage.free_spots() == [2, 3]


# ---------------------------------------------------------------------------------------------------------
# Section 8.7: bookkeeping


def books_scene() -> FakeView:
    """Robot at (95, 200); bucket 0 (a) on spot 0 (145, 150), bucket 1 on spot 3 (20, 20); spots 1 (95, 150)
    and 2 (145, 250) free."""
    view = FakeView(
        Scene(robots=[(95, 200)], spots=[(145, 150), (95, 150), (145, 250), (20, 20)], buckets=[0, 3])
    )
    view.stock(0, "a")
    view.set_requests(view.request("a"))
    return view


def test_a_spot_is_freed_at_pickup_and_a_bucket_set_down_rejoins_the_idle_order_last():
    view = books_scene()
    allocator = allocator_for(view)
    assert allocator.next_task(0) == DeliverLetter(0, view.request("a"))
    assert view.storage.free_spots() == [1, 2]
    view.pick_up(allocator, 0, 0)
    assert view.storage.free_spots() == [0, 1, 2]  # at once, not when the delivery ends
    assert view.idle == [1]  # claimed while carried
    # The delivery is done; nothing else to do: store at the closest free spot, spot 1 (50 away; spot 0 and
    # spot 2 are hypot(50, 50) away).
    assert allocator.next_task(0) == StoreBucket(0, 1)
    assert view.storage.free_spots() == [0, 2]
    view.set_down(allocator, 0, 1)
    assert view.idle == [1, 0]
    assert view.storage.stored_spot(0) == 1
    view.storage.check()
    # The reservation is cleared: the robot may be sent to store again.
    view.give(0, 1)
    assert isinstance(allocator.next_task(0), StoreBucket)


@pytest.mark.parametrize("lose", [True, False])
def test_a_failed_pickup_loses_the_request_unless_the_quirk_is_off(lose):
    view = books_scene()
    view.set_requests(view.request("a"), view.request("q"))
    allocator = allocator_for(view, lose_request_on_failed_pickup=lose)
    task = allocator.next_task(0)
    assert task == DeliverLetter(0, view.request("a"))
    allocator.task_aborted(0, task)  # the pickup failed: the robot carries nothing
    assert view.idle == [1, 0]  # the bucket is idle again, at the back
    assert view.storage.stored_spot(0) == 0  # it never left its spot
    if lose:
        assert view.word_manager.items == [view.request("q")]  # never requested again
    else:
        assert view.word_manager.items == [view.request("q"), view.request("a")]  # given back at the end


@pytest.mark.parametrize("lose", [True, False])
def test_a_failed_pickup_for_a_bundle_loses_the_bundle_unless_the_quirk_is_off(lose):
    view = books_scene()
    view.set_requests()
    view.set_bundles(bundle("a", 0), bundle("b", 0))
    allocator = allocator_for(view, lose_request_on_failed_pickup=lose)
    task = allocator.next_task(0)
    assert isinstance(task, FetchBundle)
    allocator.task_aborted(0, task)
    rest = [b for b in [bundle("a", 0), bundle("b", 0)] if b != task.bundle]
    assert view.letter_manager.items == (rest if lose else [*rest, task.bundle])
    assert sorted(view.idle) == [0, 1]


def test_an_abort_with_a_bucket_that_still_holds_the_letter_gives_the_request_back():
    # Not a failed pickup: the robot carries the task's bucket, which still holds the letter, so even the
    # reference gives the request back (at the end).
    view = books_scene()
    view.set_requests(view.request("a"), view.request("q"))
    allocator = allocator_for(view)
    task = allocator.next_task(0)
    view.pick_up(allocator, 0, 0)
    allocator.task_aborted(0, task)
    assert view.word_manager.items == [view.request("q"), view.request("a")]
    assert view.idle == [1]  # carried, so still claimed


def test_an_aborted_store_frees_its_reserved_spot():
    view = books_scene()
    view.give(0, 1)
    view.set_requests()
    allocator = allocator_for(view)
    task = allocator.next_task(0)
    assert task == StoreBucket(1, 1)
    allocator.task_aborted(0, task)
    assert view.storage.free_spots() == [1, 2, 3]
    assert isinstance(allocator.next_task(0), StoreBucket)  # no reservation is left behind


def test_the_books_refuse_what_the_reference_never_does():
    view = books_scene()
    view.give(0, 1)
    view.set_requests()
    allocator = allocator_for(view)
    assert allocator.next_task(0) == StoreBucket(1, 1)
    # Asked again before setting down: a second reservation would leave the first dangling (8.7).
    with pytest.raises(RuntimeError, match="holds spot 1"):
        allocator.next_task(0)
    # Setting down anywhere but the reserved spot.
    with pytest.raises(RuntimeError, match="not at its reserved spot 1"):
        allocator.bucket_set_down(0, 1, 2)
