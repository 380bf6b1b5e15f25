"""Coverage mission coordinator (docs/architecture.md §1, issue 8): the behaviour tree that cuts the area
into sub-areas, plans each, drives it pose by pose and re-plans what was missed.

ROS-free: ``subareas`` (tiling), ``gaps`` (re-plan targets), ``mission`` (config and state),
``behaviours`` and ``tree`` (py_trees), ``report`` and ``rescore`` (results). The ROS
adapters live in ``coverage_nav.ros.coordinator_node`` and ``coverage_nav.ros.monitor_node``.
"""
