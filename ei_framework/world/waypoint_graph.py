"""The kernel's waypoint graph of a greedy-world layout: routing and crowding (``docs/greedy-world.md`` 3-4).

:class:`~ei_framework.world.waypoint_layout.WaypointLayout` describes the graph as arrays; the route search
runs once per waypoint per robot, so it lives in the kernel (``cpp/kernel/waypoint_graph.hpp``). This is the
one place that hands the layout's arrays over, so that no caller passes them by hand.
"""

from __future__ import annotations

from ei_framework import _kernel
from ei_framework.world.waypoint_layout import WaypointLayout

CROWDING_PENALTY_ROBOT_DIAMETERS = 5
"""The reference adds five robot diameters to a waypoint's estimate per robot whose current waypoint it is."""

MAX_EXPANSIONS = 1000
"""The reference's search gives up after this many expansions (it never does on the default 294 waypoints)."""


def waypoint_graph(
    layout: WaypointLayout, robot_radius: float, seed: int, *, max_expansions: int = MAX_EXPANSIONS
) -> _kernel.WaypointGraph:
    """The kernel graph of ``layout`` with no robot on any waypoint.

    Args:
        layout: The greedy world's layout.
        robot_radius: Robot radius, map units; sets the crowding penalty (``2 * robot_radius`` per diameter).
        seed: Seed of the search's tie priority over waypoints.
        max_expansions: Expansions after which a search steps towards the node it has just taken.
    """
    return _kernel.WaypointGraph(
        layout.positions,
        layout.out_offsets,
        layout.edge_target,
        layout.edge_weight,
        layout.is_spot,
        crowding_penalty=CROWDING_PENALTY_ROBOT_DIAMETERS * 2 * robot_radius,
        max_expansions=max_expansions,
        seed=seed,
    )
