# terrain-30 with three pop-up threats across its optimum path, unknown to the mission planner:
# the pop-ups of `hexnav experiment table4 --seed 1` (place_popups, seed 1). The default scenario of
# deploy/hexnav.sh run.
name: terrain-30-popups
grid:
  layout: hex
  rows: 30
  cols: 30
  spacing_m: 1000
  map: |
    ....###..........###..###....G
    .....###......##..###..##.....
    .....###.....###..###.........
    .....####.....##...####.......
    ...#######..........###.......
    ...########..........#........
    ...####.###............#......
    ....###..###...........###....
    .........###...........###....
    ...........#............###...
    .............#..........###...
    ##..........###..........##...
    ##..........####............#.
    ###...........###..........###
    ##............##..........####
    ..........................####
    ..###...........##........##.#
    ...###...........###..........
    ...###...........###..........
    ...####...........###.........
    ...####...........###.........
    ......#............####.......
    #.......#...........#.........
    ##.....###...........###......
    #......####.........####......
    .........###........######....
    .........##.........######....
    ..........#..........######...
    ............##..........###...
    S...........###..........####.
start: [0, 0]
goal: [29, 29]
cost:
  k1: 1
  k2: 1
threats:
  - name: radar-1
    center_m: [7100, 6700]
    radius_m: 3800
    cost_per_km: {dist: zigzag, params: [2, 3, 4.5]}
  - name: em-1
    center_m: [11300, 1700]
    radius_m: 3400
    cost_per_km: {dist: normal, params: [2.2, 0.5]}
  - name: em-3
    center_m: [2200, 12400]
    radius_m: 2600
    cost_per_km: {dist: linear, params: [0.6, 1.2]}
  - name: radar-2
    center_m: [16000, 12300]
    radius_m: 4000
    cost_per_km: {dist: linear, params: [2, 3]}
  - name: sam-1
    center_m: [12100, 16900]
    radius_m: 3400
    cost_per_km: {dist: lognormal, params: [0.7, 0.4]}
  - name: em-2
    center_m: [21800, 5400]
    radius_m: 2800
    cost_per_km: {dist: constant, params: [2.2]}
  - name: radar-3
    center_m: [22400, 20400]
    radius_m: 3800
    cost_per_km: {dist: zigzag, params: [1.5, 2.5, 3.5]}
  - name: sam-2
    center_m: [17200, 26400]
    radius_m: 3400
    cost_per_km: {dist: normal, params: [2.2, 0.3]}
popups:
  - name: popup-1
    center_m: [20575, 16349]
    radius_m: 494
    appear_s: 694.8
  - name: popup-2
    center_m: [25501, 14753]
    radius_m: 583
    appear_s: 799.2
  - name: popup-3
    center_m: [27085, 15939]
    radius_m: 500
    appear_s: 849.3
