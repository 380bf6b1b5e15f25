"""Motion primitives the coordinator's leaves drive straight to the base (as Nav2's
behaviour server holds back_up and drive_on_heading): the U-turn arc (``arc``), the escape
off a moving track's path (``escape``), the drive off an edge (``drive_off``)."""
