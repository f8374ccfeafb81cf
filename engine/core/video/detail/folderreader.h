// SPDX-License-Identifier: GPL-3.0-or-later
// Private to engine/core/video: VideoReader over an EPIC-style frame folder.
#pragma once

#include "core/video/videoreader.h"

#include <memory>
#include <string>

namespace hp::core::detail {

/// `frame_%010d.jpg` (or `.png`) files numbered 1..N without gaps; index k is file k+1.
class FrameFolderReader final : public VideoReader {
public:
    /// Lists the folder and reads the first frame for the size. Throws FileError when there
    /// are no frame files, they mix extensions, do not start at 1 or have a gap (naming the
    /// first missing file), or the first frame does not decode; CanceledError when
    /// `options.feedback` is cancelled during the listing.
    static std::unique_ptr<FrameFolderReader> open(const std::filesystem::path& folder,
                                                   const VideoOpenOptions& options);

    /// `folder/frame_<index+1, 10 digits>.<extension>`.
    std::filesystem::path framePath(std::int64_t index) const;

protected:
    void readFrame(std::int64_t index, cv::Mat& out, Access access) override;
    /// Nothing to do: frame files are independent pictures.
    void skipFrame(std::int64_t) override {}
    double timeOf(std::int64_t index) const override;

private:
    FrameFolderReader(std::filesystem::path folder, VideoInfo info, std::string extension);

    std::string m_extension;
    std::string m_bytes; ///< the last file read, kept to reuse its allocation
};

} // namespace hp::core::detail
