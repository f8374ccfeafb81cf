# SPDX-License-Identifier: GPL-3.0-or-later
# Writes torch.save files of mixed Python values for tst_torchfile, in both container formats.
# Usage: /usr/bin/python3 torchfilereference.py OUTDIR
import sys

import torch

out = sys.argv[1]
base = torch.arange(12, dtype=torch.float32).reshape(3, 4)
values = {
    "int": 7,
    "negative": -300000,
    "wide": 2**40,
    "float": 1.5,
    "text": "h\u00e9llo",
    "list": [1, 2, 3],
    "tuple": (1, "a"),
    "none": None,
    "flag": True,
    "half": torch.tensor([0.5, -2.0], dtype=torch.float16),
    "long": torch.tensor([[1, -2], [3, 4]], dtype=torch.int64),
    "base": base,
    "view": base.t()[1:],  # a strided view into base's storage, offset 1
    "empty": torch.zeros(0, 5),
}
torch.save(values, f"{out}/values.pth")
torch.save(values, f"{out}/values_legacy.pth", _use_new_zipfile_serialization=False)
