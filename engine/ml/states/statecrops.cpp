// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/states/statecrops.h"

#include "core/base/error.h"
#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/imaging/pillowresample.h"
#include "core/io/csv.h"
#include "core/labels/epicstatesexport.h"
#include "core/video/videoreader.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>

namespace fs = std::filesystem;

namespace hp::ml {
namespace {

constexpr std::array<std::string_view, 10> kTrain{"P01", "P03", "P06", "P08", "P13",
                                                  "P17", "P21", "P25", "P26", "P29"};
constexpr std::array<std::string_view, 7> kValidation{"P04", "P05", "P07", "P14",
                                                      "P22", "P23", "P27"};
constexpr std::array<std::string_view, 11> kTest{"P02", "P10", "P12", "P15", "P16", "P19",
                                                 "P20", "P24", "P28", "P30", "P31"};

template <std::size_t N>
bool contains(const std::array<std::string_view, N>& list, std::string_view v)
{
    return std::find(list.begin(), list.end(), v) != list.end();
}

} // namespace

std::string_view epicStatesSplit(std::string_view participant) noexcept
{
    if (contains(kTrain, participant))
        return "train";
    if (contains(kValidation, participant))
        return "validation";
    if (contains(kTest, participant))
        return "test";
    return "";
}

std::vector<StateBoxLabel> readSynthStateLabels(const fs::path& csv)
{
    const core::CsvTable table = core::CsvTable::read(csv);
    const std::size_t video = table.column("video_id"),
                      participant = table.column("participant_id"), frame = table.column("frame"),
                      object = table.column("object"), state = table.column("state"),
                      left = table.column("left"), top = table.column("top"),
                      right = table.column("right"), bottom = table.column("bottom");
    std::vector<StateBoxLabel> out;
    for (const core::CsvRow& row : table.rows()) {
        try {
            StateBoxLabel l;
            l.video = row.fields[video];
            l.participant = row.fields[participant];
            l.frame = core::parseInt(row.fields[frame], "frame");
            l.object = row.fields[object];
            l.states = row.fields[state];
            l.box = {core::parseDouble(row.fields[left], "left"),
                     core::parseDouble(row.fields[top], "top"),
                     core::parseDouble(row.fields[right], "right"),
                     core::parseDouble(row.fields[bottom], "bottom")};
            if (!l.box.isValid() || l.frame < 0)
                throw core::InvalidArgument("box", "is not a valid box on a frame >= 0");
            out.push_back(std::move(l));
        } catch (const core::InvalidArgument& e) {
            throw table.rowError(row, e.what());
        }
    }
    return out;
}

StateCropsSummary writeStateCrops(const std::vector<StateBoxLabel>& labels,
                                  const std::function<fs::path(const std::string&)>& videoPath,
                                  const fs::path& cropDir, const fs::path& labelsCsv, int size,
                                  core::Feedback& feedback)
{
    fs::create_directories(cropDir);
    // Per video, labels in frame order so each video is read forwards once.
    std::map<std::string, std::vector<std::size_t>> byVideo;
    for (std::size_t i = 0; i < labels.size(); ++i)
        if (!epicStatesSplit(labels[i].participant).empty())
            byVideo[labels[i].video].push_back(i);
    StateCropsSummary summary;
    summary.unassigned = std::int64_t(labels.size());
    std::vector<std::optional<core::EpicStatesCsvRow>> rows(labels.size());
    std::int64_t done = 0;
    for (auto& [video, indices] : byVideo) {
        std::stable_sort(indices.begin(), indices.end(), [&](std::size_t a, std::size_t b) {
            return labels[a].frame < labels[b].frame;
        });
        const auto reader = core::VideoReader::open(videoPath(video));
        cv::Mat bgr;
        std::int64_t loaded = -1;
        for (std::size_t i : indices) {
            feedback.throwIfCanceled();
            const StateBoxLabel& l = labels[i];
            if (l.frame != loaded) {
                reader->frame(l.frame, bgr);
                loaded = l.frame;
            }
            const core::Box px = l.box.scaled(bgr.cols, bgr.rows);
            const auto c =
                core::epicStatesCropBox({px.left, px.top, px.right, px.bottom}, bgr.cols, bgr.rows);
            const cv::Rect rect{int(c[0]), int(c[1]), int(c[2] - c[0]), int(c[3] - c[1])};
            if (rect.width < 1 || rect.height < 1)
                continue;
            cv::Mat rgb;
            cv::cvtColor(bgr(rect), rgb, cv::COLOR_BGR2RGB);
            const cv::Mat resized =
                core::pillowResize(rgb, cv::Size(size, size), core::PillowFilter::Lanczos);
            cv::Mat out;
            cv::cvtColor(resized, out, cv::COLOR_RGB2BGR);
            const std::string file =
                core::str(l.video, "_", l.frame, "_", done, "_", rect.x, "_", rect.y, ".jpg");
            std::vector<std::uint8_t> jpeg;
            cv::imencode(".jpg", out, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95});
            core::writeFileAtomic(
                cropDir / file,
                std::string_view(reinterpret_cast<const char*>(jpeg.data()), jpeg.size()));
            const std::string_view split = epicStatesSplit(l.participant);
            rows[i] = core::EpicStatesCsvRow{0,    l.object,           l.states,
                                             file, std::string(split), l.participant};
            ++summary.crops;
            --summary.unassigned;
            (split == "train"        ? summary.train
             : split == "validation" ? summary.validation
                                     : summary.test)++;
            feedback.setProgress(double(++done), double(labels.size()), "crops");
        }
    }
    std::vector<core::EpicStatesCsvRow> written;
    for (auto& row : rows)
        if (row) {
            row->index = std::int64_t(written.size());
            written.push_back(std::move(*row));
        }
    core::writeFileAtomic(labelsCsv, core::epicStatesCsv(written));
    return summary;
}

} // namespace hp::ml
