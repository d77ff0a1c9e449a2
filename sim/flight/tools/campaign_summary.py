#!/usr/bin/env python3
"""Summarises popup_campaign CSVs (docs/experiments.md#pop-up-campaign), on the seeds all of them share.

    campaign_summary.py NAME=FILE.csv [NAME=FILE.csv ...]
"""
import csv
import sys


def load(path):
    with open(path, newline="") as f:
        return {int(r["seed"]): r for r in csv.DictReader(f)}


def main(args):
    runs = [(a.split("=", 1)[0], load(a.split("=", 1)[1])) for a in args]
    seeds = set.intersection(*(set(r) for _, r in runs))
    print(f"{len(seeds)} common seeds")
    print("| run | missions | reached | held | false dead ends (pop-up margin) | false dead ends (terrain margin too) | violations | pop-ups entered after appear_s (flights) | max depth m |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, rows in runs:
        rs = [rows[s] for s in sorted(seeds)]
        n = len(rs)
        reached = sum(r["reached"] == "1" for r in rs)
        held = sum(r["held"] == "1" for r in rs)
        false_dead = sum(r["false_dead_end"] == "1" for r in rs)
        # CSVs written before the terrain-margin check have no such column.
        strict = (str(sum(r["false_dead_end_strict"] == "1" for r in rs)) if "false_dead_end_strict" in rs[0] else "-") if rs else "-"
        viol = sum(int(r["violations"]) > 0 for r in rs)
        inc = sum(int(r["incursions"]) for r in rs)
        inc_f = sum(int(r["incursions"]) > 0 for r in rs)
        depth = max((float(r["incursion_depth_m"]) for r in rs), default=0.0)
        print(f"| {name} | {n} | {reached} ({100.0 * reached / n:.1f} %) | {held} | {false_dead} | {strict} | {viol} | {inc} ({inc_f}) | {depth:.0f} |")
    if len(runs) >= 2:
        a, b = runs[0][1], runs[1][1]
        fixed = sum(a[s]["reached"] == "0" and b[s]["reached"] == "1" for s in seeds)
        lost = sum(a[s]["reached"] == "1" and b[s]["reached"] == "0" for s in seeds)
        print(f"\n{runs[0][0]} -> {runs[1][0]}: {fixed} missions now reach the goal, {lost} no longer do")
        reasons = {}
        for s in seeds:
            if b[s]["held"] == "1":
                reasons[b[s]["end_reason"]] = reasons.get(b[s]["end_reason"], 0) + 1
        for k, v in sorted(reasons.items(), key=lambda kv: -kv[1]):
            print(f"  {runs[1][0]} held: {v} x {k}")
        for name, rows in runs:
            held = [s for s in sorted(seeds) if rows[s]["held"] == "1"]
            print(f"  {name} held seeds: " + " ".join(f"{s}{'*' if rows[s]['false_dead_end'] == '1' else ''}" for s in held)
                  + "  (* a false dead end)")


if __name__ == "__main__":
    main(sys.argv[1:])
