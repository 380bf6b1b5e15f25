"""The base of every leaf of the mission tree.

Behaviours do no work themselves: they read and write the shared ``MissionState``, ask
the mission stages (``coordinator.stages``) for the geometry and hand the rest to the
collaborators of ``coordinator.interfaces``. Action-like leaves follow the py_trees
pattern: ``initialise()`` sends, ``update()`` polls and maps the answer to
RUNNING/SUCCESS/FAILURE, ``terminate()`` cancels what still runs.
"""
from __future__ import annotations

import py_trees

from coverage_nav.coordinator.mission import MissionState


class MissionBehaviour(py_trees.behaviour.Behaviour):
    """A leaf that sees the mission state and the collaborators."""

    def __init__(self, name: str, mission: MissionState, planner=None, nav=None, world=None):
        super().__init__(name)
        self.mission, self.planner, self.nav, self.world = mission, planner, nav, world
