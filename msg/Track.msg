# One moving person or machine of people/tracks (docs/architecture.md §5): the coordinator's
# tracker (perception/tracks.py) reports it only once its motion held over time.
uint32 id                     # the tracker's id, kept while the track lives
geometry_msgs/Point position  # m, in the array's frame at its stamp (z 0)
geometry_msgs/Vector3 velocity  # m/s, in the array's frame (constant-velocity Kalman filter; z 0)
float32 radius                # m, of the body as seen (at least the tracker's min_radius)
