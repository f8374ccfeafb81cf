// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "ml/acp/detail/acpnet.h"

#include <filesystem>

namespace hp::ml::detail {

/// The GUN-71 classifier of a `train grasp` checkpoint, on `device`, in eval mode with its
/// parameters frozen (requires_grad false). Throws core::FileError naming the file when it is
/// not a GUN-71 checkpoint or does not fit the network.
GraspNet loadGraspNet(const std::filesystem::path& file, torch::Device device);

} // namespace hp::ml::detail
