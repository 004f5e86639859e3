"""``hierarchical_q``: learn the method class and, per class, its parameter (paper section 4.2.2).

One stateless Q learner chooses among the classes of the action set (methods by name); for the chosen
class a second stateless Q learner chooses among that class's members (its parameter values). Both are
updated with the same EI, with the same rate, simultaneously.

The kernel runs this rule too (``kernel_program``). This class keeps the standard library's generator, which
the kernel reproduces draw for draw (``_kernel.MersenneRandom``), so Figures 5 and 8 give the runs they always
gave whichever path decides; switching to ``_kernel.Random`` would change every hierarchical result.
"""

from __future__ import annotations

from typing import Any

from ei_framework.api import KernelQ, Learner, register_learner
from ei_plugins.learners.epsilon_greedy import epsilon_greedy_min, greedy_min
from ei_plugins.learners.stateless_q import QParams


@register_learner("hierarchical_q")
class HierarchicalQ(Learner):
    """Class-level and member-level Q tables per robot."""

    Params = QParams

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.members = [self.actions.members(c) for c in range(len(self.actions.classes))]
        self.class_q = [[0.0] * len(self.members) for _ in range(self.n_robots)]
        # Member tables per class, in member order.
        self.member_q = [[[0.0] * len(m) for m in self.members] for _ in range(self.n_robots)]
        self.position = [0] * self.actions.size  # an action's index within its class
        for members in self.members:
            for k, action in enumerate(members):
                self.position[action] = k

    def choose(self, robot: int, state: int) -> int:
        """Class first, then a member of it, both epsilon-greedy on the smallest Q."""
        epsilon = self.params.epsilon
        cls = epsilon_greedy_min(self.class_q[robot], epsilon, self.random)
        return self.members[cls][epsilon_greedy_min(self.member_q[robot][cls], epsilon, self.random)]

    def update(self, robot: int, action: int, cost: float, state: int, next_state: int) -> None:
        """The same EI updates the class's and the member's Q."""
        rho = self.params.rho
        cls = self.actions.class_of[action]
        class_q = self.class_q[robot]
        class_q[cls] += rho * (cost - class_q[cls])
        member_q = self.member_q[robot][cls]
        k = self.position[action]
        member_q[k] += rho * (cost - member_q[k])

    def greedy_action(self, robot: int, state: int) -> int:
        """Best class, then its best member (first on ties)."""
        return self.greedy_member(robot, greedy_min(self.class_q[robot]))

    def greedy_member(self, robot: int, cls: int) -> int:
        """The parameter a robot would use for a class now (the paper fixes parameters from these)."""
        return self.members[cls][greedy_min(self.member_q[robot][cls])]

    def kernel_program(self) -> KernelQ:
        """Exactly this rule and draw order, so the kernel may run it (this class stays the reference)."""
        p = self.params
        return KernelQ(
            multistate=False, rho=p.rho, epsilon=p.epsilon, seed=self.seed, classes=self.actions.class_of
        )
