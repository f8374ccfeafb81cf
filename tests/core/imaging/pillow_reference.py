# SPDX-License-Identifier: GPL-3.0-or-later
"""Pillow reference outputs for tst_pillowimaging (run with /usr/bin/python3).

Usage: pillow_reference.py JOBS.json. Each job names a raw uint8 input (shape [h, w] or
[h, w, 3]), an operation and a raw output file to write. Exits 3 when Pillow is missing so
the test can skip.
"""
import json
import sys

try:
    import numpy as np
    from PIL import Image, ImageFilter
except ImportError as e:
    print(f"missing module: {e}", file=sys.stderr)
    sys.exit(3)

FILTERS = {
    "nearest": Image.NEAREST,
    "box": Image.BOX,
    "bilinear": Image.BILINEAR,
    "hamming": Image.HAMMING,
    "bicubic": Image.BICUBIC,
    "lanczos": Image.LANCZOS,
}


def run(job):
    if job["op"] == "encode-png":
        # PNG files written by Pillow with the given options, for the decoder test.
        a = np.fromfile(job["input"], dtype=np.uint8).reshape(job["shape"])
        Image.fromarray(a, job["mode"]).save(job["output"], **job.get("options", {}))
        return
    if job["op"] == "decode-png":
        im = Image.open(job["input"])
        im.load()
        np.asarray(im).tofile(job["output"])
        return
    a = np.fromfile(job["input"], dtype=np.uint8).reshape(job["shape"])
    im = Image.fromarray(a)
    op = job["op"]
    if op == "resize":
        out = im.resize(tuple(job["size"]), FILTERS[job["filter"]])
    elif op == "gaussian":
        out = im.filter(ImageFilter.GaussianBlur(job["radius"]))
    elif op == "boxblur":
        out = im.filter(ImageFilter.BoxBlur(job["radius"]))
    elif op == "crop":
        out = im.crop(tuple(job["box"]))
    else:
        raise ValueError(op)
    np.asarray(out).tofile(job["output"])


def main():
    with open(sys.argv[1]) as f:
        jobs = json.load(f)
    for job in jobs:
        run(job)
    print(Image.__version__ if hasattr(Image, "__version__") else "")


if __name__ == "__main__":
    main()
