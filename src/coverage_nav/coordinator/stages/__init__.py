"""The mission stages' geometry, ROS-free, each module named for what it computes:
``area_check``, ``subareas``, ``headland``, ``replan_targets``, ``coverage_gain``,
``plan_requests`` (the re-plan policy), ``turn_room``, ``clearance``, ``runs``,
``u_turns``; ``area_maps`` holds the rasters of the area several of them share."""
