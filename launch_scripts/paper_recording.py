#!/usr/bin/env python3
"""hqp-record JSONL of the paper scenario graph run -> one CSV line per solver cycle.

usage: paper_recording.py RECORDING.jsonl OUT.csv

Columns: t (s, from the first diagnostics sample), seq, state_seq, status, solve_ms, cycle_ms,
iterations, active_ineq, w_<level> (||w_k|| per level), then the joint positions (q_<joint>) of
the robot_state sample the cycle used (matched by state_seq; empty when it was not recorded).
The offline runner (hqp-paper) logs the same per step, with task errors and the time split.
"""
import csv
import json
import sys


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    states, diags = {}, []
    with open(sys.argv[1]) as f:
        for line in f:
            try:
                s = json.loads(line)
            except ValueError:
                continue
            d = s.get("data", {})
            if s.get("topic") == "robot_state":
                states[d.get("seq")] = d
            elif s.get("topic") == "solver_diagnostics":
                diags.append((s.get("t", 0.0), d))
    if not diags:
        print("paper_recording: no solver_diagnostics in the recording", file=sys.stderr)
        return 1
    levels = diags[0][1].get("level_names", [])
    joints = []
    for st in states.values():
        joints = st.get("name", [])
        break
    t0 = diags[0][0]
    with open(sys.argv[2], "w", newline="") as out:
        w = csv.writer(out)
        w.writerow(["t", "seq", "state_seq", "status", "solve_ms", "cycle_ms", "iterations", "active_ineq"]
                   + ["w_" + n for n in levels] + ["q_" + j for j in joints])
        for t, d in diags:
            st = states.get(d.get("state_seq"))
            q = st.get("position", []) if st else []
            slack = d.get("level_slack_norms", [])
            w.writerow([f"{t - t0:.6f}", d.get("seq"), d.get("state_seq"), d.get("status"),
                        1e3 * d.get("solve_time", 0.0), 1e3 * d.get("cycle_time", 0.0), d.get("iterations"),
                        d.get("active_set_size")] + list(slack) + (list(q) if len(q) == len(joints) else [""] * len(joints)))
    print(f"paper_recording: {len(diags)} cycles, {len(states)} states")
    return 0


if __name__ == "__main__":
    sys.exit(main())
