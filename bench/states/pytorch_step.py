# SPDX-License-Identifier: GPL-3.0-or-later
# The same training step as bench_states_train's "pure" rate, in PyTorch: torchvision ResNet
# trunk + FeatureExtractor head + projections (reference.md §3.1, §3.5), NT-Xent (§3.2),
# Adam, on random tensors. Prints one JSON line with img/s.
# Usage: /usr/bin/python3 pytorch_step.py METHOD BATCH SIZE THREADS STEPS
import json
import sys
import time

import torch
import torch.nn as nn
import torchvision

method, batch, size, threads, steps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
torch.set_num_threads(threads)
torch.manual_seed(0)


class FeatureExtractor(nn.Module):
    def __init__(self):
        super().__init__()
        trunk = torchvision.models.resnet18()
        trunk.fc = nn.Identity()
        self.trunk = trunk
        self.head = nn.Sequential(nn.Linear(512, 512), nn.Dropout(0.4), nn.ReLU(),
                                  nn.Linear(512, 512), nn.ReLU())

    def forward(self, x):
        return self.head(self.trunk(x))


class ProjectionNet(nn.Module):
    def __init__(self, heads):
        super().__init__()
        self.network = FeatureExtractor()
        self.heads = nn.ModuleList([nn.Linear(512, 128) for _ in range(heads)])


class HandPoseNet(nn.Module):
    def __init__(self):
        super().__init__()
        self.network = FeatureExtractor()
        self.pe_head = nn.Sequential(nn.Linear(100, 512), nn.Dropout(0.4), nn.ReLU(),
                                     nn.Linear(512, 512))
        self.fuse = nn.Sequential(nn.Linear(1024, 512), nn.Dropout(0.4), nn.ReLU())
        self.projection = nn.Linear(512, 128)

    def forward(self, hands, pose):
        return self.projection(self.fuse(torch.cat([self.network(hands), self.pe_head(pose)], 1)))


def nt_xent(zi, zj, tau=0.1):
    n = zi.shape[0]
    r = torch.cat([zj, zi], 0)
    norms = r.norm(dim=1, keepdim=True)
    s = r @ r.t() / (norms * norms.t()).clamp_min(1e-8)
    logits = (s / tau).masked_fill(torch.eye(2 * n, dtype=torch.bool), float("-inf"))
    idx = torch.arange(2 * n)
    return (torch.logsumexp(logits, 1) - logits[idx, (idx + n) % (2 * n)]).sum() / (2 * n)


ohc = method == "tsc+ohc"
obj = ProjectionNet(2 if ohc else 1)
params = list(obj.parameters())
hand = None
if ohc:
    hand = HandPoseNet()
    params += list(hand.parameters())
opt = torch.optim.Adam(params, lr=1e-4)
groups = 4 if ohc else 2
images = [torch.randn(batch, 3, size, size) for _ in range(groups)]
pose = torch.randn(batch, 100)


def step():
    opt.zero_grad()
    proj = lambda x, h: obj.heads[h](obj.network(x))
    loss = nt_xent(proj(images[0], 0), proj(images[1], 0))
    if ohc:
        loss = 0.5 * loss + 0.5 * nt_xent(proj(images[2], 1), hand(images[3], pose))
    loss.backward()
    opt.step()


step()  # warm-up
start = time.perf_counter()
for _ in range(steps):
    step()
seconds = time.perf_counter() - start
print(json.dumps({"method": method, "batch": batch, "size": size, "threads": threads,
                  "steps": steps, "img_per_s": groups * batch * steps / seconds,
                  "torch": torch.__version__}))
