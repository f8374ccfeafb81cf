// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace hp::core {

class PyValue;

/// One frame of the GAO benchmark (reference 7.1): the dict in `<stem>_proc.xz`.
/// Masks are CV_8UC1 images of the frame size (480x640 in the benchmark), values 0/255 as
/// stored. `masks`, `objectIds` and `tax` are aligned (one entry per annotated object);
/// `ordObjectIds`, `ordTax`, `ordMasks` and `orgOrdMasks` are aligned (the evaluated objects).
struct GaoFrame {
    std::vector<cv::Mat> masks;
    std::vector<int> objectIds;        ///< YCB-Video class ids 0..20
    std::vector<std::vector<int>> tax; ///< 1-based grasp ids (1..33) per object; may be empty
    std::vector<std::int64_t> order;   ///< depth/occlusion order, a permutation of the objects
    std::vector<int> ordObjectIds;
    std::vector<std::vector<int>> ordTax;
    std::vector<cv::Mat> ordMasks;    ///< the masks the evaluator uses
    std::vector<cv::Mat> orgOrdMasks; ///< the raw masks of the same objects
    std::string origName;             ///< YCB-Video source, e.g. "/data/0049/000070-color.png\n"
    std::int64_t origIndex = 0;
};

/// Loads `<stem>_proc.xz`: LZMA, then the safe unpickler, then the checks: every key present
/// with the right type, the aligned lists of equal length, `order` a permutation of the
/// object indices, every mask a 2-D uint8 array of one common size. Throws core::FileError
/// "path: reason" (for example "path: 3 masks but 4 object_ids").
GaoFrame loadGaoFrame(const std::filesystem::path& path);

/// The checks and conversion of loadGaoFrame on an unpickled value; throws core::Error.
GaoFrame parseGaoFrame(const PyValue& value);

} // namespace hp::core
