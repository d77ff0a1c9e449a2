# Eight vehicles on terrain-30-popups (the 30x30 terrain, its 8 threat zones and its three
# pop-ups, which no plan knows of): corner to corner and edge to edge, crossing in the middle,
# three of them launched a little later.
name: fleet-terrain-30-8
grid:
  layout: hex
  rows: 30
  cols: 30
  spacing_m: 1000
  map: |
    ....###..........###..###.....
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
    ............###..........####.
vehicles:
  - {id: 1, start: [0, 0], goal: [29, 29]}
  - {id: 2, start: [29, 29], goal: [0, 1]}
  - {id: 3, start: [0, 29], goal: [29, 0]}
  - {id: 4, start: [29, 1], goal: [1, 29]}
  - {id: 5, start: [14, 0], goal: [19, 29]}
  - {id: 6, start: [19, 28], goal: [14, 1], launch_s: 10}
  - {id: 7, start: [0, 15], goal: [29, 15], launch_s: 5}
  - {id: 8, start: [29, 14], goal: [0, 16], launch_s: 15}
fleet:
  separation_m: 150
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
