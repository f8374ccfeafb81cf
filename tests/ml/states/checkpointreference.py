# SPDX-License-Identifier: GPL-3.0-or-later
# Python's view of a HandProbe state-feature checkpoint (tst_trainer): torch.load reads it, and
# its object trunk loads strictly into a torchvision ResNet-18.
# Usage: /usr/bin/python3 checkpointreference.py CHECKPOINT
import json
import sys

import torch
import torchvision

ckpt = torch.load(sys.argv[1])
assert ckpt["format"] == "handprobe-states", ckpt["format"]
config = json.loads(ckpt["config"])
prefix = "network.trunk."
trunk = {k[len(prefix):]: v for k, v in ckpt["object"].items() if k.startswith(prefix)}
model = torchvision.models.resnet18()
missing, unexpected = model.load_state_dict(trunk, strict=False)
assert not unexpected, unexpected
assert missing == ["fc.weight", "fc.bias"], missing
print(json.dumps({"method": ckpt["method"], "epoch": ckpt["epoch"], "batch": config["batch"],
                  "train_loss": [float(v) for v in ckpt["train_loss"]]}))
