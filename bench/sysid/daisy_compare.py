#!/usr/bin/python3
"""DaISy records identified by cvarl and by Octave's n4sid, every model scored
by the same code (`cvarl predict --json` on the validation part).

For each record: the first SPLIT of its rows identify, the rest validate.
cvarl identifies with its default options (`cvarl identify --save`); n4sid
(bench/sysid/daisy_n4sid.m) at its own order (largest singular-value gap)
and at cvarl's chosen order. Each n4sid model is written as a cvarl model
file (l = 1, no state map: cvarl predict starts both predictions from their
least-squares initial states) and scored by `cvarl predict`: one-step fit %
(the Kalman predictor) and simulation fit % (the free run), the mean over
outputs. Stable means rho(A) < 1 and rho(A - K C) < 1.

  /usr/bin/python3 bench/sysid/daisy_compare.py --cvarl build/bin/cvarl \
      --data ../shared/data/daisy          (bench/sysid/daisy_compare.sh wraps it)
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

# Identification on the first fraction of the rows, validation on the rest.
# DaISy gives no standard split for these records: two thirds for all.
SPLIT = 2.0 / 3.0
RECORDS = [
    "dryer", "ballbeam", "robot_arm", "flutter", "CD_player_arm", "glassfurnace", "exchanger",
    "heating_system", "dryer2", "winding", "steamgen", "cstr",
]


def read_record(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    inputs = [c for c in header if c.startswith("u")]
    outputs = [c for c in header if c.startswith("y")]
    if len(inputs) + len(outputs) != len(header):
        sys.exit(f"{path}: every column must be an input u* or an output y*")
    order = [header.index(c) for c in inputs + outputs]
    return inputs, outputs, [[r[i] for i in order] for r in body]


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def read_octave_matrices(path):
    out = {}
    with open(path) as f:
        for line in f:
            parts = line.split()
            name, r, c = parts[0], int(parts[1]), int(parts[2])
            out[name] = np.array([float(v) for v in parts[3:]]).reshape(r, c)
    return out


def n4sid_model(octave_dir, csv_path, m, order, inputs, outputs, work, tag):
    """n4sid's model as a cvarl model file, or (None, reason)."""
    out = os.path.join(work, tag + ".txt")
    call = f"daisy_n4sid('{csv_path}', {m}, {order}, '{out}')"
    r = run(["octave-cli", "-q", "--no-gui", "--path", octave_dir, "--eval", call])
    if r.returncode != 0 or not os.path.exists(out):
        last = (r.stderr.strip().splitlines() or ["octave failed"])[-1]
        return None, last
    mats = read_octave_matrices(out)
    n = mats["A"].shape[0]
    model = {
        "l": 1, "n": n,
        "A": mats["A"].tolist(), "B": mats["B"].tolist(), "C": mats["C"].tolist(),
        "D": mats["D"].tolist(), "K": mats["K"].tolist(), "R": mats["R"].tolist(),
        "u_mean": mats["u_mean"].ravel().tolist(), "y_mean": mats["y_mean"].ravel().tolist(),
        "input_names": inputs, "output_names": outputs,
    }
    path = os.path.join(work, tag + ".json")
    with open(path, "w") as f:
        json.dump(model, f)
    return path, None


def stable(model_path):
    with open(model_path) as f:
        j = json.load(f)
    if j["n"] == 0:
        return True
    a, c, k = (np.array(j[key], dtype=float) for key in ("A", "C", "K"))
    rho = lambda x: max(abs(np.linalg.eigvals(x)))
    return rho(a) < 1 and rho(a - k @ c) < 1


def score(cvarl, model_path, valid_csv):
    """(one-step fit %, simulation fit %, stable) or the error line."""
    r = run([cvarl, "predict", "--model", model_path, "--data", valid_csv, "--json"])
    if r.returncode != 0:
        return None, r.stderr.strip()
    j = json.loads(r.stdout)
    return (j["one_step_fit_mean"], j["free_run_fit_mean"], stable(model_path)), None


def cells(scored):
    if scored[0] is None:
        return ["fails", "fails", "-"]
    one, sim, ok = scored[0]
    fmt = lambda v: "n/a" if v is None else (f"{v:.1f}" if abs(v) < 1000 else f"{v:.1e}")
    return [fmt(one), fmt(sim), "yes" if ok else "no"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cvarl", required=True, help="the cvarl program")
    ap.add_argument("--data", required=True, help="the DaISy directory (its README lists them)")
    ap.add_argument("--records", default=",".join(RECORDS), help="comma-separated record names")
    args = ap.parse_args()
    octave_dir = os.path.dirname(os.path.abspath(__file__))
    notes = []
    print("| record | split (ident / valid rows) | cvarl l, n | one-step fit % | sim fit % | stable "
          "| n4sid n | one-step fit % | sim fit % | stable "
          "| n4sid at cvarl's n: one-step fit % | sim fit % | stable |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory(prefix="daisy_compare_") as work:
        for name in args.records.split(","):
            inputs, outputs, rows = read_record(os.path.join(args.data, name + ".csv"))
            cut = int(np.floor(SPLIT * len(rows)))
            ident, valid = os.path.join(work, name + "_ident.csv"), os.path.join(work, name + "_valid.csv")
            write_csv(ident, inputs + outputs, rows[:cut])
            write_csv(valid, inputs + outputs, rows[cut:])
            print(f"{name}: identifying", file=sys.stderr)
            own = os.path.join(work, name + "_cvarl.json")
            r = run([args.cvarl, "identify", "--data", ident, "--inputs", ",".join(inputs),
                     "--outputs", ",".join(outputs), "--save", own])
            if r.returncode != 0:
                sys.exit(f"{name}: cvarl identify failed: {r.stderr.strip()}")
            with open(own) as f:
                j = json.load(f)
            l, n = j["l"], j["n"]
            row = [name, f"first 2/3 ({cut} / {len(rows) - cut})", f"{l}, {n}"]
            scored = score(args.cvarl, own, valid)
            row += cells(scored)
            for tag, order in (("n4sid_own", 0), ("n4sid_at_cvarl", n)):
                path, err = n4sid_model(octave_dir, ident, len(inputs), order, inputs, outputs,
                                        work, name + "_" + tag)
                if path is None:
                    notes.append(f"{name}, n4sid {'own order' if order == 0 else f'n = {order}'}: {err}")
                    row += (["fails"] if order == 0 else []) + ["fails", "fails", "-"]
                    continue
                if order == 0:
                    with open(path) as f:
                        row.append(str(json.load(f)["n"]))
                s = score(args.cvarl, path, valid)
                if s[0] is None:
                    notes.append(f"{name}, n4sid {'own order' if order == 0 else f'n = {order}'}: {s[1]}")
                row += cells(s)
            if scored[0] is None:
                notes.append(f"{name}, cvarl: {scored[1]}")
            print("| " + " | ".join(row) + " |", flush=True)
        for note in notes:
            print("\n- " + note.replace(work + "/", ""))


if __name__ == "__main__":
    main()
