# people/tracks (docs/architecture.md §5): every moving track of one obstacle cloud, at its
# rate; an empty array says that nothing moves (the costmaps' people layer then clears).
Header header                 # stamp: the cloud's; frame_id: the tracker's frame (map)
coverage_nav/Track[] tracks   # moving tracks only (a static box never appears here)
