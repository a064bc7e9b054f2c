#!/usr/bin/env python3
"""Scores rules for choosing the shooter among its learners, offline.

Reads run directories made with `[schedule] evaluate_learners = true` and
`shooter_choice = "final"` or `"pooled"` (so that results.json's `restarts`
has, per method, every shooter learner's first validation `shooter`, its
validation after the passer's second turn `shooter_final` and its play of
the evaluation's trials `shooter_eval`), and prints, per rule and
collision weight, the mean evaluation shooting and collisions of the
learner the rule would choose, paired against paper.toml's earlier rule
("first", weight 2.0). docs/learning.md, "Choosing the shooter after the
passer's second turn" (session 17).

    python3 scripts/choice-rules.py [--method cva] RUN_DIR...
"""
import argparse
import json
import math
import statistics
import sys


def fail(message):
    """Bad input: one line on stderr, exit code 2."""
    print(f"choice-rules: {message}", file=sys.stderr)
    sys.exit(2)


def learners(run, method):
    """The three lists of shooter entries of one run, or exit with a message."""
    path = f"{run}/results.json"
    try:
        with open(path) as f:
            entries = json.load(f)["restarts"][method]
    except (OSError, KeyError, json.JSONDecodeError) as e:
        fail(f"{path}: no restarts for method {method} ({e})")
    lists = [[x for x in entries if x["robot"] == r] for r in ("shooter", "shooter_final", "shooter_eval")]
    if not lists[0] or any(len(x) != len(lists[0]) for x in lists):
        fail(f"{path}: run it with evaluate_learners = true and shooter_choice "
             f'"final" or "pooled" (entries: {", ".join(str(len(x)) for x in lists)})')
    return lists


def best(scores, tie):
    b = tie
    for k, s in enumerate(scores):
        if s > scores[b]:
            b = k
    return b


def choose(rule, w, first, final):
    def score(v):
        return v["shoot_success"] - w * v["collisions"]

    first_choice = best([x["shoot_success"] - 2.0 * x["collisions"] for x in first], 0)
    if rule == "first":
        return best([score(x) for x in first], 0)
    if rule == "final":
        return best([score(x) for x in final], first_choice)
    return best([score(a) + score(b) for a, b in zip(first, final)], first_choice)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--method", default="cva")
    p.add_argument("runs", nargs="+")
    a = p.parse_args()
    runs = [learners(r, a.method) for r in a.runs]
    n = len(runs)

    def outcome(rule, w):
        picks = [choose(rule, w, f, g) for f, g, _ in runs]
        ev = [e[k] for (_, _, e), k in zip(runs, picks)]
        return ([100.0 * x["shoot_success"] / x["trials"] for x in ev],
                [100.0 * x["collisions"] / x["trials"] for x in ev])

    def paired(x, y):
        d = [u - v for u, v in zip(x, y)]
        se = statistics.stdev(d) / math.sqrt(n) if n > 1 else float("nan")
        return f"{statistics.mean(d):+5.2f} +- {se:4.2f}"

    base_s, base_c = outcome("first", 2.0)
    print(f"{n} runs, method {a.method}; shooting and collisions % of the evaluation, "
          "paired against first / 2.0")
    for rule in ("first", "final", "pooled"):
        for w in (0.5, 1.0, 1.5, 2.0, 2.5, 3.0):
            s, c = outcome(rule, w)
            print(f"{rule:<7} w {w:<4} shoot {statistics.mean(s):6.2f} ({paired(s, base_s)})  "
                  f"collisions {statistics.mean(c):5.2f} ({paired(c, base_c)})")
    oracle_s = [100.0 * max(e, key=lambda x: x["shoot_success"] - 2.0 * x["collisions"])["shoot_success"]
                / e[0]["trials"] for _, _, e in runs]
    print(f"oracle (chosen by the evaluation itself, w 2.0): shoot {statistics.mean(oracle_s):6.2f}")


if __name__ == "__main__":
    main()
