# SPDX-License-Identifier: GPL-3.0-or-later
"""Reference values for tst_averageprecision (run with /usr/bin/python3).

Reads a JSON list of jobs from argv[1] and prints a JSON list of results:
  {"op": "argsort", "values": [...]}                 -> np.argsort(values) (default kind)
  {"op": "step_ap", "scores": [...], "labels": [...]} -> sklearn average_precision_score
  {"op": "trapezoid_ap", "positives": [256 counts], "negatives": [256 counts]}
                                                      -> EPIC-ROI AP (bench/eval/roi_reference.py)
Exits 3 when NumPy or scikit-learn is missing, so the test can skip.
"""
import json
import os
import sys

try:
    import numpy as np
    from sklearn.metrics import average_precision_score
except ImportError as e:
    print(f"missing module: {e}", file=sys.stderr)
    sys.exit(3)

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "..", "bench", "eval"))
from roi_reference import trapezoid_ap  # noqa: E402


def run(job):
    if job["op"] == "argsort":
        return np.argsort(np.array(job["values"], dtype=np.float64)).tolist()
    if job["op"] == "step_ap":
        return float(average_precision_score(np.array(job["labels"]), np.array(job["scores"])))
    if job["op"] == "trapezoid_ap":
        values = np.arange(256, dtype=np.float64) / 255
        pos = np.repeat(values, job["positives"])
        neg = np.repeat(values, job["negatives"])
        y = np.r_[np.ones(pos.size, bool), np.zeros(neg.size, bool)]
        return trapezoid_ap(y, np.r_[pos, neg])
    raise ValueError(job["op"])


with open(sys.argv[1]) as f:
    print(json.dumps([run(job) for job in json.load(f)]))
