// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/objecttracker.h"

#include <algorithm>
#include <utility>

namespace hp::core {
namespace {

/// A new track's entry buffer: most tracks are dropped young, so this covers them without
/// regrowth (and their buffers are reused).
constexpr std::size_t kInitialEntries = 64;

} // namespace

ObjectTracker::ObjectTracker(ObjectTrackerOptions options)
    : m_options(options)
{
}

void ObjectTracker::close(ObjectTrack&& track)
{
    if (int(track.entries.size()) > m_options.minLength) {
        track.index = int(m_kept.size());
        m_kept.push_back(std::move(track));
        return;
    }
    track.entries.clear();
    m_spareEntries.push_back(std::move(track.entries));
}

// The assignment of this frame's edges into m_assigned and m_pairCost.
void ObjectTracker::assign(int rows, int cols)
{
    m_assigned.resize(std::size_t(rows));
    if (!m_sparse.solve(m_edges, rows, cols, m_assigned)) {
        m_cost.assign(std::size_t(rows) * std::size_t(cols), 0.0);
        for (const CostEdge& e : m_edges)
            m_cost[std::size_t(e.row) * std::size_t(cols) + std::size_t(e.col)] = e.cost;
        const std::span<const int> solved = m_solver.solve(m_cost, rows, cols);
        std::copy(solved.begin(), solved.end(), m_assigned.begin());
    }
    // A pair without an edge costs 0 (an unconfident or disjoint object): never kept.
    m_pairCost.assign(std::size_t(rows), 0.0);
    for (const CostEdge& e : m_edges)
        if (m_assigned[std::size_t(e.row)] == e.col)
            m_pairCost[std::size_t(e.row)] = e.cost;
}

void ObjectTracker::addFrame(std::span<const ObjectDetection> objects)
{
    const int rows = int(m_active.size());
    const int cols = int(objects.size());
    // Branch-free selection: whether a detection is confident is a coin toss to the CPU.
    m_confident.resize(std::size_t(cols));
    std::size_t confident = 0;
    for (int j = 0; j < cols; ++j) {
        m_confident[confident] = j;
        confident += double(objects[j].score) > m_options.scoreThreshold ? 1 : 0;
    }
    m_confident.resize(confident);
    // The overlap test of every track with every confident object, the bulk of the work:
    // the confident boxes side by side (one array per coordinate), each pair tested with
    // one `&` of four comparisons, the overlapping pairs collected without a branch (most
    // pairs do not overlap, and which do is unpredictable), then only those get an IoU. A
    // NaN coordinate fails the test, and iou() would give 0 for it too.
    m_left.resize(confident);
    m_top.resize(confident);
    m_right.resize(confident);
    m_bottom.resize(confident);
    for (std::size_t k = 0; k < confident; ++k) {
        const Box& b = objects[m_confident[k]].box;
        m_left[k] = b.left;
        m_top[k] = b.top;
        m_right[k] = b.right;
        m_bottom[k] = b.bottom;
    }
    m_pairs.resize(std::size_t(rows) * confident);
    std::size_t pairs = 0;
    for (int t = 0; t < rows; ++t) {
        const Box& a = m_active[std::size_t(t)].track.last.box;
        for (std::size_t k = 0; k < confident; ++k) {
            const bool overlap = (a.right > m_left[k]) & (m_right[k] > a.left) &
                                 (a.bottom > m_top[k]) & (m_bottom[k] > a.top);
            m_pairs[pairs] = {t, m_confident[k]};
            pairs += overlap ? 1 : 0;
        }
    }
    m_edges.clear();
    for (std::size_t p = 0; p < pairs; ++p) {
        const auto [t, j] = m_pairs[p];
        const double overlap = iou(m_active[std::size_t(t)].track.last.box, objects[j].box);
        if (overlap != 0.0)
            m_edges.push_back({t, j, -overlap});
    }
    assign(rows, cols);

    // Survivors keep their order and move down over the closed tracks; new tracks follow.
    m_objectTaken.assign(std::size_t(cols), 0);
    int survivors = 0;
    for (int t = 0; t < rows; ++t) {
        Active& active = m_active[std::size_t(t)];
        const int j = m_assigned[std::size_t(t)];
        if (j >= 0 && -m_pairCost[std::size_t(t)] > m_options.iouThreshold) {
            m_objectTaken[std::size_t(j)] = 1;
            active.track.last = objects[j];
            active.track.entries.push_back({m_frame, j});
            if (!m_options.quirks.cumulativeMissBuffer)
                active.buffer = 0;
        } else {
            ++active.buffer;
            ++active.track.missCount;
            if (active.buffer > m_options.frameBuffer) {
                close(std::move(active.track));
                continue;
            }
        }
        if (survivors != t)
            m_active[std::size_t(survivors)] = std::move(active);
        ++survivors;
    }
    m_active.resize(std::size_t(survivors));
    for (const int j : m_confident) {
        if (m_objectTaken[std::size_t(j)])
            continue;
        Active& started = m_active.emplace_back();
        if (m_spareEntries.empty()) {
            started.track.entries.reserve(kInitialEntries);
        } else {
            started.track.entries = std::move(m_spareEntries.back());
            m_spareEntries.pop_back();
        }
        started.track.entries.push_back({m_frame, j});
        started.track.last = objects[j];
    }
    ++m_frame;
}

std::vector<ObjectTrack> ObjectTracker::finish()
{
    for (Active& active : m_active)
        close(std::move(active.track));
    std::vector<ObjectTrack> kept = std::move(m_kept);
    m_active.clear();
    m_kept.clear();
    m_frame = 0;
    return kept;
}

std::vector<ObjectTrack> linkObjectTracks(std::span<const FrameDetections> frames,
                                          const ObjectTrackerOptions& options)
{
    ObjectTracker tracker(options);
    for (const FrameDetections& frame : frames)
        tracker.addFrame(frame.objects);
    return tracker.finish();
}

} // namespace hp::core
