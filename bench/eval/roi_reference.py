#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""EPIC-ROI evaluation in Python with Pillow + NumPy (reference.md §6.3), the yardstick for
`handprobe eval roi`: same inputs, same protocol, written the way the reference evaluator
works (per-pixel pooling, sorting-based precision-recall curve with scikit-learn 1.0.1
semantics, np.argsort + np.trapz).

    /usr/bin/python3 roi_reference.py --gt ROI_DATA --frames annotated_frames.json \
        --pred DIR --split test [--blur 25] [--mask-rcnn DIR --mask-rcnn-weight 2]

Prints one JSON object: {"split", "frames", "ap": {cat: {dilation: ap}}, "counts", "seconds"}.
Each prediction is loaded and resized once per frame (the reference reloads it for every
category and slack; that only costs time). Memory: the pooled pixels of one category/slack at
a time.
"""
import argparse
import json
import os
import sys
import time

import numpy as np
from PIL import Image, ImageFilter

CATEGORIES = ["1234", "1", "2", "3", "4"]
DILATIONS = [0, 20]
FACTOR = 5
SIZE = (1920 // FACTOR, 1080 // FACTOR)


def precision_recall_curve(y_true, scores):
    """scikit-learn 1.0.1 precision_recall_curve: truncated at full recall, reversed."""
    order = np.argsort(scores, kind="mergesort")[::-1]
    scores = scores[order]
    y_true = y_true[order]
    distinct = np.where(np.diff(scores))[0]
    idx = np.r_[distinct, y_true.size - 1]
    tps = np.cumsum(y_true, dtype=np.float64)[idx]
    fps = 1 + idx - tps
    thresholds = scores[idx]
    precision = tps / (tps + fps)
    precision[np.isnan(precision)] = 0
    recall = tps / tps[-1]
    last = tps.searchsorted(tps[-1])
    sl = slice(last, None, -1)
    return np.r_[precision[sl], 1], np.r_[recall[sl], 0], thresholds[sl]


def trapezoid_ap(y_true, scores):
    """EPIC-ROI AP: trapezoid over the PR points sorted by recall (np.argsort, quicksort)."""
    precision, recall, _ = precision_recall_curve(y_true, scores)
    order = np.argsort(recall)
    return float(np.trapz(precision[order], recall[order]))


def load_prediction(path, mrcnn_path, blur, weight):
    """The 384x216 float map the reference scores (values 0..255)."""
    method = Image.open(path)
    if mrcnn_path is None:
        small = method.resize(SIZE, Image.LANCZOS)
        if blur:
            small = small.filter(ImageFilter.GaussianBlur(blur // FACTOR))
        return np.asarray(small).astype(np.float64)
    if blur:
        method = method.filter(ImageFilter.GaussianBlur(blur))
    mrcnn = np.asarray(Image.open(mrcnn_path)).astype(np.float64)
    pred = (weight * mrcnn + 1 * np.asarray(method).astype(np.float64)) / (weight + 1)
    pred = np.clip(pred / 255, 0, 1)
    small = Image.fromarray((pred * 255).astype(np.uint8)).resize(SIZE, Image.LANCZOS)
    return np.asarray(small).astype(np.float64)


def evaluate(args):
    with open(args.frames) as f:
        names = json.load(f)[args.split + "_images"]
    stems = [n[:-4] if n.endswith(".png") else n for n in names]
    stems = [s for s in stems
             if os.path.exists(os.path.join(args.pred, f"final_{s}.png"))] if args.allow_missing else stems
    predictions = {}
    for s in stems:
        mrcnn = os.path.join(args.mask_rcnn, f"final_{s}.png") if args.mask_rcnn else None
        predictions[s] = load_prediction(os.path.join(args.pred, f"final_{s}.png"), mrcnn,
                                         args.blur, args.mask_rcnn_weight)
    ap = {}
    counts = {}
    for cat in CATEGORIES:
        ap[cat] = {}
        counts[cat] = {}
        for d in DILATIONS:
            labels = []
            scores = []
            ignored = hands = 0
            for s in stems:
                gt = Image.open(os.path.join(args.gt, f"GT{d}_cat{cat}", s + ".png"))
                gt = np.asarray(gt.resize(SIZE, Image.NEAREST))
                keep = (gt == 0) | (gt == 255)
                labels.append(gt[keep] == 255)
                scores.append(predictions[s][keep] / 255)
                ignored += int((gt == 64).sum())
                hands += int((gt == 128).sum())
            y = np.concatenate(labels)
            sc = np.concatenate(scores)
            ap[cat][str(d)] = trapezoid_ap(y, sc) if y.any() else None
            counts[cat][str(d)] = {"positives": int(y.sum()), "negatives": int((~y).sum()),
                                   "ignored": ignored, "hands": hands}
    return {"split": args.split, "frames": len(stems), "ap": ap, "counts": counts}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--gt", required=True)
    p.add_argument("--frames", required=True)
    p.add_argument("--pred", required=True)
    p.add_argument("--split", choices=["val", "test"], required=True)
    p.add_argument("--blur", type=int, default=0)
    p.add_argument("--mask-rcnn", dest="mask_rcnn")
    p.add_argument("--mask-rcnn-weight", dest="mask_rcnn_weight", type=float, default=2)
    p.add_argument("--allow-missing", dest="allow_missing", action="store_true")
    args = p.parse_args()
    t0 = time.perf_counter()
    result = evaluate(args)
    result["seconds"] = time.perf_counter() - t0
    json.dump(result, sys.stdout)
    print()


if __name__ == "__main__":
    main()
