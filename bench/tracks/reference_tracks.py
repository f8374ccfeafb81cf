#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""A straightforward Python + NumPy/SciPy implementation of HandProbe's track mining.

It follows /work/shared/docs/reference.md (§1a matching, §2.1 object tracks, §2.2 hand tracks,
§2.3 ACP frames) the way the authors' scripts do it: plain Python loops, a fresh cost matrix
and `scipy.optimize.linear_sum_assignment` per frame, `scipy.ndimage.median_filter` and
`generic_filter(np.nanmedian)` for smoothing. It is the baseline of bench/tracks and the
oracle of tests/core/tracks/tst_pythonreference.

Input (JSON): {"videos": [{"id": "V", "fps": 59.94, "width": 456, "height": 256,
  "frames": [{"hands": [[l, t, r, b, score, state, offset_x, offset_y, side], ...],
              "objects": [[l, t, r, b, score], ...]}, ...]}, ...]}
Output (JSON on stdout, or --out): per video its object tracks (entries, misses, samples,
segments), hand tracks and ACP frames; with --time also the mining time of --kind.
"""
import argparse
import json
import sys
import time
import warnings

import numpy as np
from scipy.ndimage import generic_filter, median_filter
from scipy.optimize import linear_sum_assignment

CONF_THRESH = 0.2
IOU_THRESH = 0.4
FRAME_BUFFER = 8
MIN_TRACK_LENGTH = 32
LEFT, RIGHT = 0, 1


class Quirks:
    def __init__(self, fixed):
        self.cumulative_buffer = not fixed
        self.upper_median = not fixed
        self.frame_hand_indexing = not fixed
        self.run_end_drops_last = not fixed


def iou(a, b):
    iw = max(0.0, min(a[2], b[2]) - max(a[0], b[0]))
    ih = max(0.0, min(a[3], b[3]) - max(a[1], b[1]))
    inter = iw * ih
    if inter <= 0:
        return 0.0
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return inter / union if union > 0 else 0.0


class Track:
    def __init__(self, obj, frame, index):
        self.bbox = obj
        self.len = 1
        self.buffer = 0
        self.misses = 0
        self.track = [[frame, index]]


def get_tracks(frames, quirks):
    """§2.1 get_tracks: Hungarian on -IoU, strict thresholds, the miss buffer."""
    if not frames:
        return []
    tracks = [Track(o, 0, j) for j, o in enumerate(frames[0]["objects"]) if o[4] > CONF_THRESH]
    done = []
    for i in range(len(frames) - 1):
        objs = frames[i + 1]["objects"]
        cost = np.zeros((len(tracks), len(objs)))
        for t, track in enumerate(tracks):
            for j, o in enumerate(objs):
                if o[4] > CONF_THRESH:
                    cost[t, j] = -iou(track.bbox, o)
        rows, cols = linear_sum_assignment(cost)
        matched_tracks, matched_objs = set(), set()
        for t, j in zip(rows, cols):
            if -cost[t, j] > IOU_THRESH:
                track = tracks[t]
                track.bbox = objs[j]
                track.len += 1
                track.track.append([i + 1, int(j)])
                if not quirks.cumulative_buffer:
                    track.buffer = 0
                matched_tracks.add(int(t))
                matched_objs.add(int(j))
        alive = []
        for t, track in enumerate(tracks):
            if t not in matched_tracks:
                track.buffer += 1
                track.misses += 1
                if track.buffer > FRAME_BUFFER:
                    if track.len > MIN_TRACK_LENGTH:
                        done.append(track)
                    continue
            alive.append(track)
        for j, o in enumerate(objs):
            if j not in matched_objs and o[4] > CONF_THRESH:
                alive.append(Track(o, i + 1, j))
        tracks = alive
    done.extend(t for t in tracks if t.len > MIN_TRACK_LENGTH)
    return done


def hand_object_interactions(frame, object_threshold, hand_threshold, sx=1.0, sy=1.0):
    """§1a get_hand_object_interactions: hand index -> object index."""
    objects = frame["objects"]
    candidates = [k for k, o in enumerate(objects) if o[4] >= object_threshold]
    result = {}
    if not candidates:
        return result
    centres = np.array([[(objects[k][0] * sx + objects[k][2] * sx) / 2,
                         (objects[k][1] * sy + objects[k][3] * sy) / 2] for k in candidates])
    for h, hand in enumerate(frame["hands"]):
        if hand[4] <= hand_threshold:
            continue
        p = np.array([(hand[0] * sx + hand[2] * sx) / 2 + hand[6] * sx,
                      (hand[1] * sy + hand[3] * sy) / 2 + hand[7] * sy])
        d = ((centres - p) ** 2).sum(axis=1)
        result[h] = candidates[int(np.argmin(d))]
    return result


def filter_and_dilate_track(boxes, quirks, window=10, dilation=0.2):
    b = np.array(boxes, dtype=np.float64).reshape(-1, 4)
    w = b[:, 2] - b[:, 0]
    h = b[:, 3] - b[:, 1]
    if quirks.upper_median:
        mw = median_filter(w, window, mode="reflect")
        mh = median_filter(h, window, mode="reflect")
    else:
        mw = generic_filter(w, np.median, window, mode="reflect")
        mh = generic_filter(h, np.median, window, mode="reflect")
    side = np.maximum(mw * (1 + dilation) * 228, mh * (1 + dilation) * 128)
    cx = (b[:, 0] + b[:, 2]) / 2
    cy = (b[:, 1] + b[:, 3]) / 2
    out = np.stack([cx - side / 456, cy - side / 256, cx + side / 456, cy + side / 256], axis=1)
    return np.clip(out, 0, 1)


def track_hands(track, frames, quirks):
    """§2.1 hand association per entry, with the side counters and the indexing bug."""
    count = [0, 0]
    picked = []
    for f, o in track.track:
        frame = frames[f]
        hands = frame["hands"]
        matches = hand_object_interactions(frame, 0.1, 0.1)
        kept = {}
        for side in (LEFT, RIGHT):
            scores = [hd[4] for hd in hands if hd[8] == side]
            if not scores:
                continue
            top = max(scores)
            for k, hd in enumerate(hands):
                if hd[8] == side and matches.get(k) == o and hd[4] >= top:
                    kept[side] = k
                    break
        if len(kept) == 2:
            count[LEFT] += 1
            count[RIGHT] += 1
            best = LEFT if count[LEFT] > count[RIGHT] else RIGHT
            if quirks.frame_hand_indexing:
                picked.append(0 if hands[0][8] == best else 1)
            else:
                picked.append(kept[best])
        elif len(kept) == 1:
            side, k = next(iter(kept.items()))
            count[side] += 1
            picked.append(k)
        else:
            picked.append(None)
    return picked


def mine_object_track(track, frames, rate, quirks):
    boxes = [frames[f]["objects"][o][:4] for f, o in track.track]
    crops = filter_and_dilate_track(boxes, quirks)
    hands = track_hands(track, frames, quirks)
    valid = [e for e, h in enumerate(hands) if h is not None]
    hand_crops = {}
    if valid:
        hboxes = [frames[track.track[e][0]]["hands"][hands[e]][:4] for e in valid]
        for e, box in zip(valid, filter_and_dilate_track(hboxes, quirks)):
            hand_crops[e] = box
    samples = []
    for e in range(0, len(track.track), rate):
        f, o = track.track[e]
        samples.append({
            "entry": e, "frame": f, "object": o, "crop": crops[e].tolist(),
            "hand": hands[e],
            "hand_crop": hand_crops[e].tolist() if e in hand_crops else None,
        })
    segments = []
    s = 0
    while True:
        seg = samples[256 * s: 256 * s + 256]
        if len(seg) < 32 // rate or not seg:
            break
        segments.append([256 * s, len(seg)])
        s += 1
    return {"entries": track.track, "misses": track.misses, "samples": samples,
            "segments": segments}


def mine_objects(video, quirks):
    frames = video["frames"]
    rate = 5 if video["fps"] == 50 else 6
    return [mine_object_track(t, frames, rate, quirks) for t in get_tracks(frames, quirks)]


def mine_hands(video, quirks):
    """§2.2 hoa_tracks.py with typ='hand'."""
    frames = video["frames"]
    n = len(frames)
    rate = max(1, int(video["fps"] / 10))
    out = []
    for side in (LEFT, RIGHT):
        w, h, cx, cy, sc = (np.full(n, np.nan) for _ in range(5))
        picked = [-1] * n
        objects = [-1] * n
        for i, frame in enumerate(frames):
            best = -1
            for k, hd in enumerate(frame["hands"]):
                if hd[8] == side and hd[4] > 0.8 and (best < 0 or hd[4] > frame["hands"][best][4]):
                    best = k
            if best < 0:
                continue
            hd = frame["hands"][best]
            picked[i] = best
            w[i], h[i] = hd[2] - hd[0], hd[3] - hd[1]
            cx[i], cy[i] = (hd[0] + hd[2]) / 2, (hd[1] + hd[3]) / 2
            sc[i] = hd[4]
            if frame["objects"]:
                m = hand_object_interactions(frame, 0, 0, video["width"], video["height"])
                objects[i] = m.get(best, -1)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            w, h, cx, cy, sc = (generic_filter(x, np.nanmedian, 2 * rate, mode="reflect")
                                for x in (w, h, cx, cy, sc))
        w, h = w * 1.5, h * 1.5
        boxes = np.clip(np.stack([cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2], axis=1), 0, 1)
        sc = np.where(np.isnan(sc), -1, sc)
        runs, start = [], None
        for i in range(n):
            if sc[i] != -1 and start is None:
                start = i
            elif sc[i] == -1 and start is not None:
                runs.append((start, i))
                start = None
        if start is not None:
            runs.append((start, n - 1 if quirks.run_end_drops_last else n))
        for a, b in runs:
            if b - a > 20:
                out.append({"side": side, "start": a, "end": b,
                            "boxes": boxes[a:b].tolist(), "scores": sc[a:b].tolist(),
                            "hands": picked[a:b], "objects": objects[a:b]})
    return out


def acp_frames(video, contact=True):
    """§2.3 generate_metadata.py (--contact)."""
    out = []
    for i, frame in enumerate(video["frames"]):
        if not frame["hands"]:
            continue
        best = [None, None]
        for hd in frame["hands"]:
            if contact and hd[5] not in (3, 4):
                continue
            if hd[4] > 0 and (best[hd[8]] is None or hd[4] > best[hd[8]][4]):
                best[hd[8]] = hd
        has = best[0] is not None or best[1] is not None
        out.append({"frame": i,
                    "left": best[0][:4] if best[0] is not None else None,
                    "right": best[1][:4] if best[1] is not None else None,
                    "objects": [o[:4] for o in frame["objects"] if o[4] >= 0] if has else [],
                    "scores": [o[4] for o in frame["objects"] if o[4] >= 0] if has else []})
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("input")
    parser.add_argument("--out", help="write the results here (default: stdout)")
    parser.add_argument("--kind", choices=["objects", "hands", "acp-frames", "all"], default="all")
    parser.add_argument("--fix-quirks", action="store_true")
    parser.add_argument("--time", action="store_true", help="report the mining time only")
    args = parser.parse_args()
    with open(args.input) as f:
        videos = json.load(f)["videos"]
    quirks = Quirks(args.fix_quirks)

    start = time.perf_counter()
    cpu_start = time.process_time()
    results = []
    for video in videos:
        r = {"id": video["id"]}
        if args.kind in ("objects", "all"):
            r["tracks"] = mine_objects(video, quirks)
        if args.kind in ("hands", "all"):
            r["hand_tracks"] = mine_hands(video, quirks)
        if args.kind in ("acp-frames", "all"):
            r["acp"] = acp_frames(video)
        results.append(r)
    seconds = time.perf_counter() - start
    cpu_seconds = time.process_time() - cpu_start

    frames = sum(len(v["frames"]) for v in videos)
    if args.time:
        tracks = sum(len(r.get("tracks", [])) for r in results)
        samples = sum(len(t["samples"]) for r in results for t in r.get("tracks", []))
        entries = sum(len(t["entries"]) for r in results for t in r.get("tracks", []))
        json.dump({"frames": frames, "seconds": seconds, "cpu_seconds": cpu_seconds,
                   "frames_per_cpu_second": frames / cpu_seconds,
                   "tracks": tracks, "entries": entries, "samples": samples}, sys.stdout)
        sys.stdout.write("\n")
        return
    out = open(args.out, "w") if args.out else sys.stdout
    json.dump({"videos": results}, out)
    out.write("\n")


if __name__ == "__main__":
    main()
