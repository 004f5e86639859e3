"""CoordinationMethod.respond applies the method's reflex by default; a method needs reflex() or respond()."""

from dataclasses import dataclass

import pytest

from ei_framework import _kernel as k
from ei_framework.api import METHODS, CoordinationMethod, PluginError, Reflex, Registry
from tests.methods.methodkit import conflict, fleet_of


@dataclass(frozen=True)
class NoParams:
    """Nothing to set."""


class Sideways(CoordinationMethod):
    """Reflex only: drive along the map bearing 1.0 rad for 0.4 s; none when blocked."""

    Params = NoParams
    plugin_name = "sideways"

    def reflex(self, trigger: int) -> Reflex | None:
        return Reflex(k.REFLEX_DRIVE_ABSOLUTE, 0.4, 20.0, 1.0) if trigger == k.CONFLICT else None


def test_the_default_respond_installs_the_reflex_now():
    fleet = fleet_of([(100.0, 150.0)], heading=0.3)
    Sideways(NoParams(), fleet, None).respond(conflict(0))
    assert fleet.manoeuvre_kinds[0] == k.MANOEUVRE_DRIVE
    assert fleet.headings[0] == 1.0
    fleet.advance(0.1)
    assert fleet.positions[0, 1] > 150.0  # moving along bearing 1.0 (north-east), not the old heading 0.3


def test_without_a_reflex_for_the_trigger_the_default_respond_names_the_method():
    fleet = fleet_of([(100.0, 150.0)])
    with pytest.raises(NotImplementedError, match="'sideways' has no reflex for trigger"):
        Sideways(NoParams(), fleet, None).respond(conflict(0, trigger=k.BLOCKED))


def test_a_method_with_neither_reflex_nor_respond_is_refused_when_registered():
    registry = Registry("method", CoordinationMethod)

    class Mute(CoordinationMethod):
        Params = NoParams

    with pytest.raises(PluginError, match=r"'mute': .*Mute defines neither reflex"):
        registry.register("mute")(Mute)
    assert registry.register("sideways")(Sideways) is Sideways


REFLEX_METHODS = [
    "original", "best_evade", "repel", "noise", "aggression",
    "north", "east", "south", "west", "left", "right", "forward", "back",
]  # fmt: skip


@pytest.mark.parametrize("name", REFLEX_METHODS)
def test_reflex_methods_answer_through_the_default_respond_only(name):
    # One answer, written once: a hand-written respond beside the reflex could drift from it.
    assert METHODS.get(name).respond is CoordinationMethod.respond
