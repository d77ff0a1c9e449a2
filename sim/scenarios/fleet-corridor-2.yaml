# Two vehicles head-on through one corridor: two open bays joined by a corridor one cell wide and
# six long, the only way between them. Both plans must use it (the planner's sharing cost finds no
# other way), so the vehicles meet inside it and pass by IDWA's separation and keep-right rule.
name: fleet-corridor-2
grid:
  layout: hex
  rows: 5
  cols: 16
  spacing_m: 1000
  map: |
    .....######.....
    .....######.....
    ................
    .....######.....
    .....######.....
vehicles:
  - {id: 1, start: [0, 1], goal: [4, 14]}
  - {id: 2, start: [0, 14], goal: [4, 1]}
fleet:
  separation_m: 150
cost:
  k1: 1
  k2: 1
