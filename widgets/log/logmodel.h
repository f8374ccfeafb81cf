// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/base/log.h"

#include <QAbstractTableModel>
#include <QDateTime>
#include <QString>

#include <deque>
#include <memory>

namespace hp::ui {

/// Every message of the session (engine log, job failures, GUI actions) for the log dock.
/// Keeps the newest `capacity` entries. GUI-thread only; use installEngineSink() to feed it
/// from any thread.
class LogModel : public QAbstractTableModel {
    Q_OBJECT
public:
    enum Column { TimeColumn, LevelColumn, CategoryColumn, MessageColumn, ColumnCount };
    enum Role {
        LevelRole = Qt::UserRole + 1, ///< int: core::LogLevel
    };

    explicit LogModel(QObject* parent = nullptr, int capacity = 10000);

    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation,
                        int role = Qt::DisplayRole) const override;

    void append(core::LogLevel level, const QString& category, const QString& message);

    /// Routes the engine's log (core::setLogSink) into this model, thread-safely, and also to
    /// Qt's logging category "handprobe.engine". Returns the sink so callers can uninstall it.
    std::shared_ptr<core::LogSink> installEngineSink();

private:
    struct Entry {
        QDateTime time;
        core::LogLevel level;
        QString category;
        QString message;
    };
    std::deque<Entry> m_entries;
    int m_capacity;
};

} // namespace hp::ui
