# Two people walking side by side (issue 20), 0.9 m apart centre to centre (0.3 m between
# them: the tracker's clusters may merge), back and forth across a 12 m x 8 m area of the
# open yard (people_yard), diagonally (across the lanes whichever way they run), at 1 m/s;
# their paths are parallel and equally long, so they stay abreast, turning at both ends
# 1.5-1.9 m outside the area.
map: people_yard.yaml
actors:
- type: person
  radius: 0.3
  height: 1.8
  speed: 1.0
  loop: false
  start_time: 3.0
  waypoints:
  - [3.0, -1.5]
  - [9.0, 9.5]
- type: person
  radius: 0.3
  height: 1.8
  speed: 1.0
  loop: false
  start_time: 3.0
  waypoints:
  - [3.79, -1.93]
  - [9.79, 9.07]
robot:
  start: [1.0, 1.0, 0.0]
area:
- [0.0, 0.0]
- [12.0, 0.0]
- [12.0, 8.0]
- [0.0, 8.0]
