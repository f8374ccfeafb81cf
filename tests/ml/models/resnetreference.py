# SPDX-License-Identifier: GPL-3.0-or-later
# Writes torchvision reference models for tst_resnet: randomly initialised ResNet-18/50 whose
# BN statistics and affine parameters are perturbed (so a buffer that fails to load shows),
# their state dicts as Python users save them, and the eval-mode outputs on a fixed input.
# Usage: /usr/bin/python3 resnetreference.py OUTDIR
import sys

import torch
import torchvision

out = sys.argv[1]
torch.manual_seed(0)
x = torch.rand(2, 3, 64, 80) * 2 - 1
for name in ("resnet18", "resnet50"):
    model = getattr(torchvision.models, name)()
    with torch.no_grad():
        for m in model.modules():
            if isinstance(m, torch.nn.BatchNorm2d):
                m.running_mean.uniform_(-0.2, 0.2)
                m.running_var.uniform_(0.5, 2.0)
                m.weight.uniform_(0.5, 1.5)
                m.bias.uniform_(-0.2, 0.2)
                m.num_batches_tracked.fill_(7)
    model.eval()
    with torch.no_grad():
        logits = model(x)
        trunk = torch.nn.Sequential(*list(model.children())[:-1])
        pooled = torch.flatten(trunk(x), 1)
    torch.save(model.state_dict(), f"{out}/{name}.pth")
    torch.save({"x": x, "logits": logits, "pooled": pooled}, f"{out}/{name}_io.pth")
    if name == "resnet18":
        torch.save(model.state_dict(), f"{out}/{name}_legacy.pth",
                   _use_new_zipfile_serialization=False)
        torch.save({"epoch": 3, "state_dict": {"module." + k: v for k, v in
                    model.state_dict().items()}}, f"{out}/{name}_wrapped.pth")
        torch.jit.save(torch.jit.script(model), f"{out}/{name}_script.pt")
