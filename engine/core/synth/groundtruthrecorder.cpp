// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/synth/groundtruthrecorder.h"

#include "core/synth/objectgeometry.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace hp::core {

namespace {

using nlohmann::json;

constexpr int kMinObjectTrack = 33; // "longer than 32 entries" (reference 2.1)
constexpr int kMinHandTrack = 21;   // "more than 20 frames" (reference 2.2)

json boxJson(const Box& b)
{
    return json::array({roundGt(b.left), roundGt(b.top), roundGt(b.right), roundGt(b.bottom)});
}

const ObjectTruth* findObject(const FrameTruth& f, int id)
{
    for (const ObjectTruth& o : f.objects)
        if (o.id == id)
            return &o;
    return nullptr;
}

const HandTruth* findHand(const FrameTruth& f, HandSide side)
{
    for (const HandTruth& h : f.hands)
        if (h.side == side)
            return &h;
    return nullptr;
}

/// The kinds of region (handle, knob, lid, ...) an object shows closed or open.
std::vector<std::string> regionParts(const SceneObject& o, RoiExtent extent)
{
    std::vector<std::string> parts;
    for (const double openness : {0.0, 1.0}) {
        ObjectPose pose{o.home};
        pose.openness = openness;
        addRegionParts(objectShape(o, pose), !isStationary(o.category), extent, parts);
    }
    return parts;
}

} // namespace

double roundGt(double value) noexcept
{
    return std::round(value * 1e6) / 1e6;
}

GroundTruthRecorder::GroundTruthRecorder(const Scene& scene, std::string videoId,
                                         std::string participantId, int width, int height,
                                         RoiExtent roiExtent)
    : m_scene(scene)
    , m_videoId(std::move(videoId))
    , m_participantId(std::move(participantId))
    , m_width(width)
    , m_height(height)
    , m_roiExtent(roiExtent)
    , m_labelStride(std::max(1, int(std::lround(scene.fps().value() / 2))))
{
}

void GroundTruthRecorder::add(const FrameTruth& truth)
{
    m_handBoxes += std::int64_t(truth.hands.size());
    m_objectBoxes += std::int64_t(truth.objects.size());
    if (truth.index % m_labelStride == 0) {
        for (const ObjectTruth& o : truth.objects) {
            if (o.visible < 0.8 || o.states.ambiguous)
                continue;
            StateLabel label{truth.index, o.id, {}, o.box};
            for (const std::string_view s : o.states.states)
                label.states.emplace_back(s);
            m_labels.push_back(std::move(label));
        }
    }
    m_frames.push_back(truth);
}

void GroundTruthRecorder::addRoiFrame(RoiFrame frame)
{
    m_roi.push_back(std::move(frame));
}

std::vector<TrueObjectTrack> GroundTruthRecorder::objectTracks() const
{
    std::vector<TrueObjectTrack> tracks;
    for (const SceneObject& o : m_scene.objects()) {
        int runEpisode = -1;
        int runStart = 0;
        const auto close = [&](int end) {
            if (runEpisode >= 0 && end - runStart + 1 >= kMinObjectTrack)
                tracks.push_back({0, o.id, runEpisode, runStart, end});
            runEpisode = -1;
        };
        for (const FrameTruth& f : m_frames) {
            const ObjectTruth* t = findObject(f, o.id);
            const int episode = t && t->visible >= 0.5 ? t->episode : -1;
            if (episode != runEpisode) {
                close(f.index - 1);
                if (episode >= 0) {
                    runEpisode = episode;
                    runStart = f.index;
                }
            }
        }
        close(int(m_frames.size()) - 1);
    }
    std::stable_sort(tracks.begin(), tracks.end(), [](const auto& a, const auto& b) {
        return a.start != b.start ? a.start < b.start : a.object < b.object;
    });
    for (std::size_t i = 0; i < tracks.size(); ++i)
        tracks[i].id = int(i);
    return tracks;
}

std::vector<TrueHandTrack> GroundTruthRecorder::handTracks() const
{
    std::vector<TrueHandTrack> tracks;
    for (const HandSide side : {HandSide::Left, HandSide::Right}) {
        int start = -1;
        const auto close = [&](int end) {
            if (start >= 0 && end - start + 1 >= kMinHandTrack)
                tracks.push_back({side, start, end});
            start = -1;
        };
        for (const FrameTruth& f : m_frames) {
            const HandTruth* h = findHand(f, side);
            const bool seen = h && h->visible >= 0.3;
            if (seen && start < 0)
                start = f.index;
            else if (!seen)
                close(f.index - 1);
        }
        close(int(m_frames.size()) - 1);
    }
    std::stable_sort(tracks.begin(), tracks.end(),
                     [](const auto& a, const auto& b) { return a.start < b.start; });
    return tracks;
}

std::string GroundTruthRecorder::json() const
{
    const double fps = m_scene.fps().value();
    const auto frameOf = [fps, this](double t) {
        return std::clamp(int(std::ceil(t * fps - 1e-9)), 0, std::max(0, int(m_frames.size()) - 1));
    };
    nlohmann::json doc;
    doc["format"] = "handprobe-synth-ground-truth";
    doc["version"] = 1;
    doc["video_id"] = m_videoId;
    doc["participant_id"] = m_participantId;
    doc["fps"] = fps;
    doc["fps_fraction"] = {m_scene.fps().numerator, m_scene.fps().denominator};
    doc["frame_count"] = m_frames.size();
    doc["width"] = m_width;
    doc["height"] = m_height;
    doc["detector_size"] = {456, 256};
    doc["conventions"] =
        "boxes are [left, top, right, bottom] normalised to [0,1] of the frame and clipped; "
        "frame i (0-based) is entry i of the HOA pickle, EPIC frame number i+1; offsets are "
        "normalised vectors from the hand box centre to the held object's box centre";

    nlohmann::json objects = nlohmann::json::array();
    for (const SceneObject& o : m_scene.objects()) {
        nlohmann::json states = nlohmann::json::array();
        for (const std::string_view s : applicableStates(o.category))
            states.push_back(s);
        objects.push_back({{"id", o.id},
                           {"category", categoryName(o.category)},
                           {"stationary", isStationary(o.category)},
                           {"states", states},
                           {"regions", regionParts(o, m_roiExtent)}});
    }
    doc["objects"] = objects;

    nlohmann::json episodes = nlohmann::json::array();
    for (const Episode& e : m_scene.script().episodes) {
        nlohmann::json hands = nlohmann::json::array();
        for (const HandSide side : e.hands)
            hands.push_back(handSideName(side));
        episodes.push_back({{"id", e.id},
                            {"action", actionName(e.action)},
                            {"objects", e.objects},
                            {"hands", hands},
                            {"start_frame", frameOf(e.start)},
                            {"contact_frame", frameOf(e.contact)},
                            {"release_frame", frameOf(e.release)},
                            {"end_frame", frameOf(e.end)}});
    }
    doc["episodes"] = episodes;

    nlohmann::json objectTracksJson = nlohmann::json::array();
    for (const TrueObjectTrack& t : objectTracks()) {
        objectTracksJson.push_back(
            {{"id", t.id},
             {"object", t.object},
             {"category", categoryName(m_scene.objects()[std::size_t(t.object)].category)},
             {"episode", t.episode},
             {"start", t.start},
             {"end", t.end},
             {"length", t.length()}});
    }
    doc["object_tracks"] = objectTracksJson;
    nlohmann::json handTracksJson = nlohmann::json::array();
    for (const TrueHandTrack& t : handTracks())
        handTracksJson.push_back({{"side", handSideName(t.side)},
                                  {"start", t.start},
                                  {"end", t.end},
                                  {"length", t.length()}});
    doc["hand_tracks"] = handTracksJson;

    nlohmann::json frames = nlohmann::json::array();
    for (const FrameTruth& f : m_frames) {
        nlohmann::json os = nlohmann::json::array();
        for (const ObjectTruth& o : f.objects) {
            nlohmann::json states = nlohmann::json::array();
            for (const std::string_view s : o.states.states)
                states.push_back(s);
            os.push_back({{"id", o.id},
                          {"box", boxJson(o.box)},
                          {"visible", roundGt(o.visible)},
                          {"states", states},
                          {"ambiguous", o.states.ambiguous},
                          {"in_hand", o.inHand},
                          {"episode", o.episode}});
        }
        nlohmann::json hs = nlohmann::json::array();
        for (const HandTruth& h : f.hands) {
            hs.push_back({{"side", handSideName(h.side)},
                          {"box", boxJson(h.box)},
                          {"visible", roundGt(h.visible)},
                          {"state", int(h.state)},
                          {"state_name", handStateName(h.state)},
                          {"object", h.object},
                          {"offset", {roundGt(h.offset.x), roundGt(h.offset.y)}}});
        }
        frames.push_back({{"frame", f.index}, {"objects", os}, {"hands", hs}});
    }
    doc["frames"] = frames;

    nlohmann::json roi = nlohmann::json::array();
    for (const RoiFrame& r : m_roi) {
        nlohmann::json regions = nlohmann::json::array();
        for (const TrueRoiRegion& g : r.regions)
            regions.push_back(
                {{"object", g.object},
                 {"category", categoryName(m_scene.objects()[std::size_t(g.object)].category)},
                 {"parts", g.parts},
                 {"mask", g.mask},
                 {"pixels", g.pixels},
                 {"box", boxJson(g.box)}});
        nlohmann::json entry{{"frame", r.frame},       {"frame_number", r.frame + 1},
                             {"mask", r.mask},         {"positive_pixels", r.positive},
                             {"hand_pixels", r.hands}, {"regions", regions}};
        if (!r.image.empty()) // only with stills: other worlds stay byte-identical
            entry["image"] = r.image;
        roi.push_back(std::move(entry));
    }
    doc["roi"] = {{"values", {{"positive", 255}, {"negative", 0}, {"hands", 128}}},
                  {"annotated_frames", roi}};
    return doc.dump() + "\n";
}

} // namespace hp::core
