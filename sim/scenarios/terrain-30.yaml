# 30x30 terrain in the spirit of the paper's Fig. 7(b): three ridges of massifs cross the
# start-goal diagonal, each with three passes watched by threat zones of uncertain cost, plus a
# few outlying massifs. The straight route (44 km) costs 110.3; the exact optimum flies 55 km with
# 20.21 of threat cost, F = 75.21 (k1 = k2 = 1; the paper reports 73.98-76.21).
name: terrain-30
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
