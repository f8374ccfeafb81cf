// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/geom/box.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hp::core {

class PyValue;

/// One entry of the ACP per-frame metadata (reference 1b, 2.3): the tuple
/// `((l_hand, r_hand, objects, object_scores), video_id, participant_id, frame_file_name)`.
/// Boxes are `ltrb` normalised to [0,1] of the 456x256 frame.
struct AcpFrameRecord {
    std::optional<Box> leftHand;  ///< best-scoring left hand in contact, or none
    std::optional<Box> rightHand; ///< best-scoring right hand in contact, or none
    std::vector<Box> objects;     ///< every object box of the frame
    std::vector<double> objectScores;
    std::string videoId;       ///< "P07_10"
    std::string participantId; ///< "P07"
    std::string frameFile;     ///< "frame_0000040711.jpg"

    /// The 1-based EPIC frame number in frameFile, or -1 when it is not `frame_<digits>.jpg`.
    std::int64_t frameNumber() const;

    friend bool operator==(const AcpFrameRecord&, const AcpFrameRecord&) = default;
};

/// Converts one unpickled tuple; throws core::Error naming what is wrong ("objects and
/// object_scores differ in length", "left hand: expected 4 numbers").
AcpFrameRecord parseAcpFrameRecord(const PyValue& value);

/// Reads a pickle holding one record (ACP/demo-gun71/data/*.pkl). Throws core::FileError.
AcpFrameRecord readAcpFramePickle(const std::filesystem::path& path);

/// Reads a `{train,validation}_contact_videos.pkl` list of records. Throws core::FileError
/// naming the entry index of a bad record.
std::vector<AcpFrameRecord> readAcpMetadataList(const std::filesystem::path& path);

} // namespace hp::core
