#!/usr/bin/env python3
"""courses_report.py - OUT/courses.md from scripts/courses.sh's runs.

usage: courses_report.py OUT ELAPSED_S JOBS TIME_LIMIT_S biome:course ...

Reads OUT/runs/<biome>-<seed>-<course>-<on|off>.json (lrv-drive --json) and
writes the course table (time, distance, interventions, collisions, the
ratios long over short range and the LAGR goal), the loops' worst compute
against their periods, and the map accuracy per range band, long against
short range, summed over every run.
"""
import json
import os
import sys

SEED = {"meadow": 9001, "forest": 9002, "scrub": 9003, "park": 9004, "hills": 9005}


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        print(f"courses_report: cannot read {path}: {e}", file=sys.stderr)
        return None


def fmt_run(r):
    if r is None:
        return "not run", "", "", ""
    t = f"{r['time_s']:.1f}" if r["reached_goal"] else f"not reached in {r['time_s']:.0f} ({r['goal_dist_m']:.0f} m short)"
    return t, f"{r['distance_m']:.1f}", str(r["interventions"]), str(r["collisions"])


def main():
    if len(sys.argv) < 5:
        print(__doc__, file=sys.stderr)
        return 2
    out, elapsed, jobs, limit = sys.argv[1], float(sys.argv[2]), sys.argv[3], sys.argv[4]
    courses = sys.argv[5:]
    rows, runs = [], []
    for c in courses:
        b, course = c.split(":", 1)
        name = f"{b}-{SEED[b]}-{course}"
        on = load(os.path.join(out, "runs", name + "-on.json")) if os.path.exists(os.path.join(out, "runs", name + "-on.json")) else None
        off = load(os.path.join(out, "runs", name + "-off.json")) if os.path.exists(os.path.join(out, "runs", name + "-off.json")) else None
        rows.append((b, course, name, on, off))
        runs += [r for r in (on, off) if r is not None]

    L = []
    L.append("# Courses: long-range vision on against off (seed figure 6.15), held-out worlds\n")
    L.append(f"`make courses` (scripts/courses.sh): {len(runs)} of {2 * len(courses)} runs present, "
             f"{jobs} at a time, time limit {limit} s simulated per run; this invocation took "
             f"{elapsed / 60:.1f} min wall for the runs it drove.\n")
    L.append("Time is simulated seconds to the goal (within 2 m); distance is metres driven; an "
             "intervention is the operator putting the robot back on the route after a collision "
             "or less than 1 m of progress in 30 s. The goal (LAGR): long range at most half the "
             "short-range time on every cul-de-sac and barrier course, never slower on the default "
             "courses, with 0 interventions.\n")
    L.append("| world | course | LR time s | LR dist m | LR interv. | LR coll. | SR time s | SR dist m | "
             "SR interv. | SR coll. | time LR/SR | dist LR/SR | goal met |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    met_all = True
    for b, course, name, on, off in rows:
        a, c = fmt_run(on), fmt_run(off)
        ratio_t = ratio_d = "-"
        met = "no"
        if on is not None and off is not None:
            if on["reached_goal"] and off["reached_goal"]:
                rt = on["time_s"] / off["time_s"]
                ratio_t = f"{rt:.2f}"
            elif on["reached_goal"]:
                rt = on["time_s"] / off["time_s"]
                ratio_t = f"< {rt:.2f} (SR not reached)"
            else:
                rt = None
                ratio_t = "LR not reached"
            if off["distance_m"] > 0:
                ratio_d = f"{on['distance_m'] / off['distance_m']:.2f}"
            want = 1.0 if course == "default" else 0.5
            if rt is not None and rt <= want and on["interventions"] == 0 and on["reached_goal"]:
                met = "yes"
        if met != "yes":
            met_all = False
        L.append(f"| {b}-{SEED[b]} | {course} | {a[0]} | {a[1]} | {a[2]} | {a[3]} | {c[0]} | {c[1]} | {c[2]} | "
                 f"{c[3]} | {ratio_t} | {ratio_d} | {met} |")
    L.append("")
    L.append(f"Goal met on every course: {'yes' if met_all and rows else 'no'}.\n")
    L.append("Path plots (long range and short range over the world's map, the reference route white, "
             "interventions as crosses): " + ", ".join(
                 f"[{name}](paths/{name}.png)" for _, _, name, on, off in rows if on and off) + "\n")

    # Loops: worst compute and missed periods over every run.
    names = ["fast", "slow", "planner_short", "planner_long", "controller"]
    L.append("## Loops (measured compute against the period, every run)\n")
    L.append("| loop | period ms | steps | worst ms | mean ms | missed periods | step errors |")
    L.append("|---|---|---|---|---|---|---|")
    for n in names:
        ls = [r["loops"][n] for r in runs if n in r.get("loops", {})]
        if not ls:
            continue
        steps = sum(x["steps"] for x in ls)
        mean = sum(x["mean_ms"] * x["steps"] for x in ls) / steps if steps else 0.0
        L.append(f"| {n} | {ls[0]['period_ms']:.0f} | {steps} | {max(x['worst_ms'] for x in ls):.3f} | "
                 f"{mean:.3f} | {sum(x['missed_periods'] for x in ls)} | {sum(x['step_errors'] for x in ls)} |")
    L.append("")

    # Map accuracy per band, long range against short range.
    L.append("## Map accuracy per range band, long range against short range (every map of every run)\n")
    L.append("A cell is lethal when any of its true footprint holds a lethal object or over-steep "
             "terrain. Known: cells the map has evidence for (not unexplored); correct: known cells "
             "whose lethal/free call is right; lethal found / free found: shares of the truly lethal "
             "and truly free cells the map calls so.\n")
    L.append("| band m | LR known % | LR correct % | LR lethal found % | LR free found % | "
             "SR known % | SR correct % | SR lethal found % | SR free found % |")
    L.append("|---|---|---|---|---|---|---|---|---|")
    acc = {True: {}, False: {}}
    for r in runs:
        for band in r.get("map_accuracy", {}).get("bands", []):
            k = (band["lo_m"], band["hi_m"])
            s = acc[r["long_range"]].setdefault(k, [0, 0, 0, 0, 0, 0, 0])
            for i, f in enumerate(["cells", "known", "correct", "true_lethal", "found_lethal", "true_free", "found_free"]):
                s[i] += band[f]

    def pct(a, b):
        return f"{100.0 * a / b:.1f}" if b else "-"

    for k in sorted(set(acc[True]) | set(acc[False])):
        cols = []
        for lr in (True, False):
            s = acc[lr].get(k)
            cols += [pct(s[1], s[0]), pct(s[2], s[1]), pct(s[4], s[3]), pct(s[6], s[5])] if s else ["-"] * 4
        L.append(f"| {k[0]}-{k[1]} | " + " | ".join(cols) + " |")
    L.append("")
    with open(os.path.join(out, "courses.md"), "w") as f:
        f.write("\n".join(L))
    print("\n".join(L))
    return 0


if __name__ == "__main__":
    sys.exit(main())
