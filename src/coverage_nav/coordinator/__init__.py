"""Coverage mission coordinator (docs/architecture.md §1): the behaviour tree that cuts the
area into sub-areas, plans each, drives it pose by pose and re-plans what was missed.

ROS-free, one room per job:

``mission``      the goal and the state the leaves share
``config``       its parameters (config/coordinator.yaml)
``interfaces``   what the tree asks of the planner, the navigation and the world
``bt``           the tree (``bt.tree``, read top to bottom as the mission's stages) and its leaves
``stages``       what the leaves compute: sub-areas, headland, re-plan targets and
                 planner requests, turn room, clearance, straight runs, U-turn arcs
``motion``       the primitives driven straight to the base: arcs, escapes, the drive off an edge
``localization`` the watch that stops a mission whose localizer lost the robot

The tracker of moving obstacles is in ``coverage_nav.perception``, the mission report in
``coverage_nav.evaluation``; the ROS adapters in ``coverage_nav.ros.coordinator_node`` and
``coverage_nav.ros.mission_io``.
"""
