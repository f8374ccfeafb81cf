# SPDX-License-Identifier: GPL-3.0-or-later
# torchvision reference outputs of the tensor colour operations and the bicubic resize, for
# tst_augment. Usage: /usr/bin/python3 augmentreference.py OUTDIR
import sys

import torch
import torchvision.transforms.functional as F

torch.manual_seed(0)
x = torch.rand(3, 24, 20)
out = {
    "x": x,
    "brightness": F.adjust_brightness(x, 1.37),
    "contrast": F.adjust_contrast(x, 0.42),
    "saturation": F.adjust_saturation(x, 1.61),
    "hue_pos": F.adjust_hue(x, 0.17),
    "hue_neg": F.adjust_hue(x, -0.11),
    "gray": F.rgb_to_grayscale(x, num_output_channels=3),
    # RandomResizedCrop on a tensor: crop (top 3, left 2, 15 x 11) then bicubic to 16 x 16.
    "bicubic": F.resized_crop(x, 3, 2, 15, 11, [16, 16],
                              interpolation=F.InterpolationMode.BICUBIC),
}
torch.save(out, sys.argv[1] + "/augment.pth")
