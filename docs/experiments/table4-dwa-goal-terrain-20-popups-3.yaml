name: dwa-goal-terrain-20-popups-3
grid:
  layout: hex
  rows: 20
  cols: 20
  spacing_m: 1000
  map: |
    .......#...........G
    ..........#.........
    ..##.....##.........
    #.###.....###.......
    #.##......###.......
    ###........##.......
    #...................
    ...#.........###.##.
    ..##.........######.
    ...###........#####.
    ...###........##....
    ###.###.............
    ....##..........###.
    ........#........###
    ......###........###
    .......###.....##..#
    .......###....###..#
    .........#.....##...
    ...........#........
    S.........###.......
start: [0, 0]
goal: [19, 19]
cost:
  k1: 1
  k2: 1
threats:
  - name: radar-1
    center_m: [6400, 5400]
    radius_m: 2800
    cost_per_km: {dist: zigzag, params: [1.5, 2.5, 3.5]}
  - name: em-1
    center_m: [10000, 1200]
    radius_m: 2400
    cost_per_km: {dist: normal, params: [2, 0.4]}
  - name: radar-2
    center_m: [12700, 11400]
    radius_m: 2800
    cost_per_km: {dist: linear, params: [1.5, 2.5]}
  - name: sam-site
    center_m: [8900, 16000]
    radius_m: 2400
    cost_per_km: {dist: lognormal, params: [0.5, 0.4]}
  - name: radar-3
    center_m: [16300, 7200]
    radius_m: 2400
    cost_per_km: {dist: constant, params: [1.8]}
popups:
  - name: popup-1
    center_m: [2842, 7213]
    radius_m: 361
    appear_s: 148
  - name: popup-2
    center_m: [8828, 15315]
    radius_m: 494
    appear_s: 405.8
  - name: popup-3
    center_m: [11700, 16486]
    radius_m: 583
    appear_s: 463.2
uav:
  heading_to_goal: 1
