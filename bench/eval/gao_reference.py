#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""GAO evaluation in Python (reference.md §7.2), the yardstick for `handprobe eval gao`:
lzma + pickle for the benchmark files, Pillow NEAREST for the masks, torch
F.interpolate (nearest) for the predictions, NumPy rounding and means, scikit-learn's
average_precision_score (step AP; 1.0.1 and 1.2 agree on it).

    /usr/bin/python3 gao_reference.py --dataset GAO_ROOT --pred DIR --split test [--chance]

Prints {"split", "objects", "ap": {"G01": x, ...}, "mAP", "seconds"}.
"""
import argparse
import json
import lzma
import os
import pickle
import sys
import time

import numpy as np
from PIL import Image

GRASPS = 33
SIZE = (256, 128)  # W x H


def evaluate(args):
    import torch
    import torch.nn.functional as F
    from sklearn.metrics import average_precision_score

    with open(os.path.join(args.dataset, "annotated_frames.json")) as f:
        names = json.load(f)[args.split + "_images"]
    scores, labels = [], []
    for name in names:
        stem = name[:-4] if name.endswith(".jpg") else name
        with lzma.open(os.path.join(args.dataset, args.split, stem + "_proc.xz")) as f:
            frame = pickle.load(f)
        if not args.chance:
            pred = np.load(os.path.join(args.pred, f"final_{stem}.npy"))
            pred = torch.from_numpy(pred).permute(2, 0, 1)[None]
            pred = F.interpolate(pred, size=(SIZE[1], SIZE[0]))[0].numpy()
            pred = np.round(pred * 255, 1)
        for mask, tax in zip(frame["ord_masks"], frame["ord_tax"]):
            label = np.zeros(GRASPS)
            label[[g - 1 for g in tax]] = 1
            labels.append(label)
            if args.chance:
                continue
            m = np.asarray(Image.fromarray(np.asarray(mask)).resize(SIZE, Image.NEAREST)) == 255
            scores.append([pred[c][m].mean() for c in range(GRASPS)])
    labels = np.array(labels)
    scores = np.array(scores, dtype=np.float64) if scores else None
    ap = {}
    for c in range(GRASPS):
        if labels[:, c].sum() == 0:
            continue
        key = f"G{c + 1:02d}"
        ap[key] = (float(labels[:, c].mean()) if args.chance
                   else float(average_precision_score(labels[:, c], scores[:, c])))
    return {"split": args.split, "objects": int(labels.shape[0]), "ap": ap,
            "mAP": float(np.mean(list(ap.values())))}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--dataset", required=True)
    p.add_argument("--pred")
    p.add_argument("--split", choices=["val", "test"], required=True)
    p.add_argument("--chance", action="store_true")
    args = p.parse_args()
    t0 = time.perf_counter()
    result = evaluate(args)
    result["seconds"] = time.perf_counter() - t0
    json.dump(result, sys.stdout)
    print()


if __name__ == "__main__":
    main()
