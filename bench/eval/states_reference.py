#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""EPIC-STATES metric in Python (reference.md §4.3), the yardstick for
`handprobe eval states --scores`: AP per state with opposite-state negatives
(scikit-learn average_precision_score), states without positives or negatives skipped,
mAP = unweighted mean.

    /usr/bin/python3 states_reference.py --labels epic-states-annotations.csv \
        --scores SCORES.csv --split test

Prints {"ap": {state: ap}, "mAP": m, "samples": n}.
"""
import argparse
import csv
import json
import sys

import numpy as np
from sklearn.metrics import average_precision_score

STATES = ["close", "cooked", "cut", "inhand", "open", "outofhand", "peeled", "raw", "unpeeled",
          "whole"]
OPPOSITE = {"open": "close", "close": "open", "inhand": "outofhand", "outofhand": "inhand",
            "peeled": "unpeeled", "unpeeled": "peeled", "whole": "cut", "cut": "whole",
            "cooked": "raw", "raw": "cooked"}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--labels", required=True)
    p.add_argument("--scores", required=True)
    p.add_argument("--split", choices=["val", "test", "train"], required=True)
    args = p.parse_args()
    split = "validation" if args.split == "val" else args.split
    with open(args.scores) as f:
        scores = {r["file"]: [float(r[s]) for s in STATES] for r in csv.DictReader(f)}
    labels, rows = [], []
    with open(args.labels) as f:
        for r in csv.DictReader(f):
            if r["split"] != split:
                continue
            states = {s.strip() for s in r["state"].split(",")}
            labels.append([s in states for s in STATES])
            rows.append(scores[r["file"]])
    labels = np.array(labels)
    rows = np.array(rows)
    ap = {}
    for k, state in enumerate(STATES):
        opp = STATES.index(OPPOSITE[state])
        keep = labels[:, k] | labels[:, opp]
        y = labels[keep, k]
        if y.all() or not y.any():
            continue
        ap[state] = float(average_precision_score(y, rows[keep, k]))
    json.dump({"ap": ap, "mAP": float(np.mean(list(ap.values()))), "samples": len(rows)},
              sys.stdout)
    print()


if __name__ == "__main__":
    main()
