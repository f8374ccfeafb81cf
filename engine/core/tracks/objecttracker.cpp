// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/objecttracker.h"

#include <utility>

namespace hp::core {

ObjectTracker::ObjectTracker(ObjectTrackerOptions options)
    : m_options(options)
{
}

void ObjectTracker::keep(ObjectTrack&& track)
{
    if (int(track.entries.size()) > m_options.minLength) {
        track.index = int(m_kept.size());
        m_kept.push_back(std::move(track));
    }
}

namespace {

/// iou() with a cheap exit for boxes that do not overlap, the common case across tracks.
double overlapIou(const Box& a, const Box& b) noexcept
{
    if (a.right <= b.left || b.right <= a.left || a.bottom <= b.top || b.bottom <= a.top)
        return 0.0;
    return iou(a, b);
}

} // namespace

void ObjectTracker::addFrame(std::span<const ObjectDetection> objects)
{
    const int rows = int(m_active.size());
    const int cols = int(objects.size());
    m_cost.assign(std::size_t(rows) * cols, 0.0);
    m_rowNonZero.assign(std::size_t(rows), 0);
    m_colNonZero.assign(std::size_t(cols), 0);
    m_confident.clear();
    for (int j = 0; j < cols; ++j)
        if (double(objects[j].score) > m_options.scoreThreshold)
            m_confident.push_back(j);
    bool isolated = true; // at most one non-zero cost per row and per column
    for (int t = 0; t < rows; ++t) {
        const Box& box = m_active[t].track.last.box;
        for (const int j : m_confident) {
            const double overlap = overlapIou(box, objects[j].box);
            if (overlap == 0.0)
                continue;
            m_cost[std::size_t(t) * cols + j] = -overlap;
            isolated = isolated && ++m_rowNonZero[t] == 1 && ++m_colNonZero[j] == 1;
        }
    }
    // When the non-zero costs form a partial matching, every optimal assignment contains all
    // of those pairs (swapping one in only lowers the cost), and the zero-cost pairs are
    // dropped below anyway: the kept pairs are the solver's without running it.
    std::span<const int> assigned;
    if (isolated) {
        m_direct.assign(std::size_t(rows), -1);
        for (int t = 0; t < rows; ++t)
            for (int j = 0; j < cols && m_rowNonZero[t]; ++j)
                if (m_cost[std::size_t(t) * cols + j] != 0.0)
                    m_direct[t] = j;
        assigned = m_direct;
    } else {
        assigned = m_solver.solve(m_cost, rows, cols);
    }

    m_objectTaken.assign(std::size_t(cols), 0);
    m_next.clear();
    for (int t = 0; t < rows; ++t) {
        Active& active = m_active[t];
        const int j = assigned[t];
        // The cost is 0 for unconfident objects, so this also requires a confident object.
        if (j >= 0 && -m_cost[std::size_t(t) * cols + j] > m_options.iouThreshold) {
            m_objectTaken[j] = 1;
            active.track.last = objects[j];
            active.track.entries.push_back({m_frame, j});
            if (!m_options.quirks.cumulativeMissBuffer)
                active.buffer = 0;
            m_next.push_back(std::move(active));
            continue;
        }
        ++active.buffer;
        ++active.track.missCount;
        if (active.buffer > m_options.frameBuffer)
            keep(std::move(active.track));
        else
            m_next.push_back(std::move(active));
    }
    for (const int j : m_confident) {
        if (m_objectTaken[j])
            continue;
        Active started;
        started.track.entries.push_back({m_frame, j});
        started.track.last = objects[j];
        m_next.push_back(std::move(started));
    }
    std::swap(m_active, m_next);
    ++m_frame;
}

std::vector<ObjectTrack> ObjectTracker::finish()
{
    for (Active& active : m_active)
        keep(std::move(active.track));
    std::vector<ObjectTrack> kept = std::move(m_kept);
    m_active.clear();
    m_next.clear();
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
