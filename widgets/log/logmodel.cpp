// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/log/logmodel.h"

#include <QBrush>
#include <QColor>
#include <QLoggingCategory>
#include <QPointer>

Q_LOGGING_CATEGORY(lcEngine, "handprobe.engine")

namespace hp::ui {
namespace {

class ModelSink final : public core::LogSink {
public:
    explicit ModelSink(LogModel* model)
        : m_model(model)
    {
    }

    void write(core::LogLevel level, std::string_view category, std::string_view message) override
    {
        const QString cat = QString::fromUtf8(category.data(), qsizetype(category.size()));
        const QString msg = QString::fromUtf8(message.data(), qsizetype(message.size()));
        switch (level) {
        case core::LogLevel::Debug:
            qCDebug(lcEngine).noquote() << msg;
            break;
        case core::LogLevel::Info:
            qCInfo(lcEngine).noquote() << msg;
            break;
        default:
            qCWarning(lcEngine).noquote() << msg;
            break;
        }
        QMetaObject::invokeMethod(m_model, [model = m_model, level, cat, msg] {
            if (model)
                model->append(level, cat, msg);
        });
    }

private:
    QPointer<LogModel> m_model;
};

QString levelText(core::LogLevel level)
{
    return QString::fromLatin1(core::logLevelName(level));
}

} // namespace

LogModel::LogModel(QObject* parent, int capacity)
    : QAbstractTableModel(parent)
    , m_capacity(capacity)
{
}

int LogModel::rowCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : int(m_entries.size());
}

int LogModel::columnCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : ColumnCount;
}

QVariant LogModel::data(const QModelIndex& index, int role) const
{
    if (!index.isValid() || index.row() >= int(m_entries.size()))
        return {};
    const Entry& e = m_entries[std::size_t(index.row())];
    if (role == LevelRole)
        return int(e.level);
    if (role == Qt::ForegroundRole && index.column() == LevelColumn) {
        if (e.level == core::LogLevel::Error)
            return QBrush(QColor(0xc0, 0x20, 0x20));
        if (e.level == core::LogLevel::Warning)
            return QBrush(QColor(0xb0, 0x70, 0x00));
        return {};
    }
    if (role != Qt::DisplayRole && role != Qt::ToolTipRole)
        return {};
    switch (index.column()) {
    case TimeColumn:
        return e.time.toString(QStringLiteral("HH:mm:ss"));
    case LevelColumn:
        return levelText(e.level);
    case CategoryColumn:
        return e.category;
    case MessageColumn:
        return e.message;
    }
    return {};
}

QVariant LogModel::headerData(int section, Qt::Orientation orientation, int role) const
{
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole)
        return {};
    switch (section) {
    case TimeColumn:
        return tr("Time");
    case LevelColumn:
        return tr("Level");
    case CategoryColumn:
        return tr("Source");
    case MessageColumn:
        return tr("Message");
    }
    return {};
}

void LogModel::append(core::LogLevel level, const QString& category, const QString& message)
{
    if (int(m_entries.size()) >= m_capacity) {
        beginRemoveRows({}, 0, 0);
        m_entries.pop_front();
        endRemoveRows();
    }
    const int row = int(m_entries.size());
    beginInsertRows({}, row, row);
    m_entries.push_back({QDateTime::currentDateTime(), level, category, message});
    endInsertRows();
}

std::shared_ptr<core::LogSink> LogModel::installEngineSink()
{
    auto sink = std::make_shared<ModelSink>(this);
    core::setLogSink(sink);
    return sink;
}

} // namespace hp::ui
