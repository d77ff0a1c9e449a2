# Four vehicles crossing at one pass: a plus-shaped free area three cells wide, each vehicle from
# the end of one arm to the end of the opposite one, all through the central pass at about the
# same time (two head-on pairs crossing each other).
name: fleet-cross-4
grid:
  layout: hex
  rows: 15
  cols: 15
  spacing_m: 1000
  map: |
    ######...######
    ######...######
    ######...######
    ######...######
    ######...######
    ######...######
    ...............
    ...............
    ...............
    ######...######
    ######...######
    ######...######
    ######...######
    ######...######
    ######...######
vehicles:
  - {id: 1, start: [7, 0], goal: [7, 13]}
  - {id: 2, start: [7, 14], goal: [7, 1]}
  - {id: 3, start: [0, 7], goal: [13, 7]}
  - {id: 4, start: [14, 7], goal: [1, 7]}
fleet:
  separation_m: 150
cost:
  k1: 1
  k2: 1
