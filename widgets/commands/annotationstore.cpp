// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/commands/annotationstore.h"

#include "db/connection.h"

#include <QSet>

#include <utility>

namespace hp::ui {
namespace {

/// Moves the rows of one change from `from` to `to` through `repo`, reading written rows back
/// into `to`. Works for labels and regions alike.
template <typename Record, typename Insert, typename Update, typename Remove, typename Read>
void applyOne(std::optional<Record>& from, std::optional<Record>& to, Insert insert, Update update,
              Remove remove, Read read)
{
    if (to) {
        if (from)
            update(*to);
        else
            insert(*to);
        to = read(to->id);
    } else if (from) {
        remove(from->id);
    }
}

} // namespace

AnnotationStore::AnnotationStore(db::Connection& connection, QObject* parent)
    : QObject(parent)
    , m_connection(connection)
{
}

void AnnotationStore::noteFailure(const QString& message)
{
    m_failure = message;
    Q_EMIT editFailed(message);
}

QString AnnotationStore::takeFailure()
{
    return std::exchange(m_failure, QString());
}

void AnnotationStore::applyLabels(std::vector<LabelChange>& changes, bool forward)
{
    db::LabelRepository repo(m_connection);
    db::writeTransaction(m_connection, [&] {
        const auto step = [&](LabelChange& c) {
            auto& from = forward ? c.before : c.after;
            auto& to = forward ? c.after : c.before;
            applyOne(
                from, to, [&](db::StateLabelRecord& r) { repo.insertLabel(r); },
                [&](const db::StateLabelRecord& r) { repo.updateLabel(r); },
                [&](std::int64_t id) { repo.deleteLabel(id); },
                [&](std::int64_t id) { return repo.label(id); });
        };
        if (forward)
            for (LabelChange& c : changes)
                step(c);
        else
            for (auto it = changes.rbegin(); it != changes.rend(); ++it)
                step(*it);
    });
    QList<qint64> crops;
    QSet<qint64> seen;
    for (const LabelChange& c : changes) {
        const qint64 crop = c.after ? c.after->cropId : c.before ? c.before->cropId : 0;
        if (crop && !seen.contains(crop)) {
            seen.insert(crop);
            crops.append(crop);
        }
    }
    Q_EMIT labelsChanged(crops);
}

void AnnotationStore::applyRegions(std::vector<RegionChange>& changes, bool forward)
{
    db::RoiRepository repo(m_connection);
    db::writeTransaction(m_connection, [&] {
        const auto step = [&](RegionChange& c) {
            auto& from = forward ? c.before : c.after;
            auto& to = forward ? c.after : c.before;
            applyOne(
                from, to, [&](db::RoiRegionRecord& r) { repo.insertRegion(r); },
                [&](const db::RoiRegionRecord& r) { repo.updateRegion(r); },
                [&](std::int64_t id) { repo.deleteRegion(id); },
                [&](std::int64_t id) { return repo.region(id); });
        };
        if (forward)
            for (RegionChange& c : changes)
                step(c);
        else
            for (auto it = changes.rbegin(); it != changes.rend(); ++it)
                step(*it);
    });
    QSet<qint64> frames;
    for (const RegionChange& c : changes)
        frames.insert(c.after ? c.after->frameId : c.before ? c.before->frameId : 0);
    for (qint64 frame : frames)
        if (frame)
            Q_EMIT regionsChanged(frame);
}

} // namespace hp::ui
