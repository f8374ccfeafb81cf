// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/truthmatch.h"

#include "core/base/error.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/tracks/assignmentsolver.h"

#include <nlohmann/json.hpp>

#include <algorithm>

namespace hp::core {

std::vector<TruthTrack> readTruthTracks(const std::filesystem::path& file)
{
    const std::string text = readFile(file, std::uint64_t(1) << 31);
    try {
        const nlohmann::json doc = nlohmann::json::parse(text);
        const nlohmann::json& frames = doc.at("frames");
        std::vector<TruthTrack> tracks;
        for (const nlohmann::json& t : doc.at("object_tracks")) {
            TruthTrack track;
            track.id = t.at("id").get<int>();
            track.object = t.at("object").get<int>();
            track.start = t.at("start").get<int>();
            track.end = t.at("end").get<int>();
            if (track.start < 0 || track.end < track.start ||
                std::size_t(track.end) >= frames.size())
                throw FileError(file, str("true track ", track.id, " spans frames ", track.start,
                                          "..", track.end, " of ", frames.size()));
            track.boxes.resize(std::size_t(track.length()));
            tracks.push_back(std::move(track));
        }
        // Box lookups by (object, frame) for the frames the tracks cover.
        for (TruthTrack& track : tracks) {
            for (int f = track.start; f <= track.end; ++f) {
                for (const nlohmann::json& o : frames[std::size_t(f)].at("objects")) {
                    if (o.at("id").get<int>() != track.object)
                        continue;
                    const auto& b = o.at("box");
                    track.boxes[std::size_t(f - track.start)] =
                        Box{b.at(0).get<double>(), b.at(1).get<double>(), b.at(2).get<double>(),
                            b.at(3).get<double>()};
                }
            }
        }
        return tracks;
    } catch (const nlohmann::json::exception& e) {
        throw FileError(file, str("not a synth ground-truth file: ", e.what()));
    }
}

double TruthMatching::precision() const noexcept
{
    return minedTracks ? double(matches.size()) / double(minedTracks) : 1.0;
}

double TruthMatching::recall() const noexcept
{
    return truthTracks ? double(matches.size()) / double(truthTracks) : 1.0;
}

double TruthMatching::meanLengthRatio() const noexcept
{
    if (matches.empty())
        return 0;
    double sum = 0;
    for (const TrackMatch& m : matches)
        sum += m.lengthRatio;
    return sum / double(matches.size());
}

TruthMatching& TruthMatching::operator+=(const TruthMatching& other)
{
    minedTracks += other.minedTracks;
    truthTracks += other.truthTracks;
    matches.insert(matches.end(), other.matches.begin(), other.matches.end());
    return *this;
}

double trackIou(const ObjectTrack& mined, std::span<const FrameDetections> frames,
                const TruthTrack& truth)
{
    if (mined.entries.empty())
        return 0;
    const int first = mined.entries.front().frame;
    const int last = mined.entries.back().frame;
    const int overlap = std::max(0, std::min(last, truth.end) - std::max(first, truth.start) + 1);
    const int unionFrames = (last - first + 1) + truth.length() - overlap;
    double sum = 0;
    for (const TrackEntry& e : mined.entries) {
        if (e.frame < truth.start || e.frame > truth.end)
            continue;
        const std::optional<Box>& t = truth.boxes[std::size_t(e.frame - truth.start)];
        if (t)
            sum += iou(frames[std::size_t(e.frame)].objects[std::size_t(e.object)].box, *t);
    }
    return sum / double(unionFrames);
}

TruthMatching matchTracksToTruth(std::span<const ObjectTrack> mined,
                                 std::span<const FrameDetections> frames,
                                 std::span<const TruthTrack> truth, double threshold)
{
    TruthMatching result;
    result.minedTracks = (long long)mined.size();
    result.truthTracks = (long long)truth.size();
    const int rows = int(mined.size());
    const int cols = int(truth.size());
    std::vector<double> cost(std::size_t(rows) * cols);
    for (int m = 0; m < rows; ++m)
        for (int t = 0; t < cols; ++t)
            cost[std::size_t(m) * cols + t] = -trackIou(mined[m], frames, truth[t]);
    AssignmentSolver solver;
    const std::span<const int> assigned = solver.solve(cost, rows, cols);
    for (int m = 0; m < rows; ++m) {
        const int t = assigned[m];
        if (t < 0 || -cost[std::size_t(m) * cols + t] < threshold)
            continue;
        result.matches.push_back({m, t, -cost[std::size_t(m) * cols + t],
                                  double(mined[m].entries.size()) / double(truth[t].length())});
    }
    return result;
}

} // namespace hp::core
