// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/embedding/embeddingset.h"

#include "core/base/error.h"
#include "core/io/npy.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QSet>
#include <QTextStream>

#include <map>

namespace hp::ui {
namespace {

/// One CSV record (RFC 4180 quotes; no embedded newlines).
QStringList splitCsv(const QString& line)
{
    QStringList out;
    QString cell;
    bool quoted = false;
    for (qsizetype i = 0; i < line.size(); ++i) {
        const QChar c = line[i];
        if (quoted) {
            if (c == QLatin1Char('"') && i + 1 < line.size() && line[i + 1] == QLatin1Char('"')) {
                cell += c;
                ++i;
            } else if (c == QLatin1Char('"')) {
                quoted = false;
            } else {
                cell += c;
            }
        } else if (c == QLatin1Char('"')) {
            quoted = true;
        } else if (c == QLatin1Char(',')) {
            out << cell;
            cell.clear();
        } else {
            cell += c;
        }
    }
    out << cell;
    return out;
}

} // namespace

int EmbeddingSet::defaultColourColumn() const
{
    constexpr qsizetype kMaxGroups = 64;
    for (qsizetype c = 0; c < labels.size(); ++c) {
        QSet<QString> distinct;
        for (const QString& v : labels[c]) {
            distinct.insert(v);
            if (distinct.size() > kMaxGroups)
                break;
        }
        if (distinct.size() <= kMaxGroups && distinct.size() < labels[c].size())
            return int(c);
    }
    return -1;
}

QVector<int> EmbeddingSet::categories(int column, QStringList* names) const
{
    QVector<int> out(rows, -1);
    if (column < 0 || column >= labels.size()) {
        if (names)
            names->clear();
        return out;
    }
    std::map<QString, int> index;
    for (const QString& v : labels[column])
        index.emplace(v, 0);
    QStringList sorted;
    for (auto& [value, i] : index) {
        i = int(sorted.size());
        sorted << value;
    }
    for (qint64 r = 0; r < rows; ++r)
        out[r] = index[labels[column][r]];
    if (names)
        *names = sorted;
    return out;
}

EmbeddingSet loadEmbeddingSet(const QString& npyPath)
{
    const std::string path = QFile::encodeName(npyPath).toStdString();
    const core::NdArray array = core::readNpy(path);
    if (array.shape.size() != 2 || array.shape[0] < 1 || array.shape[1] < 1)
        throw core::FileError(path,
                              "expected a 2-D array (rows x dim), got shape " + array.shapeText());
    EmbeddingSet set;
    set.source = npyPath;
    set.rows = array.shape[0];
    set.dim = int(array.shape[1]);
    if (array.dtype == core::DType::Float32) {
        const auto v = array.values<float>();
        set.features.assign(v.begin(), v.end());
    } else if (array.dtype == core::DType::Float64) {
        const auto v = array.values<double>();
        set.features.assign(v.begin(), v.end());
    } else {
        throw core::FileError(path, "expected float32 or float64 values");
    }

    const QFileInfo info(npyPath);
    // X.csv, else the X.index.csv that `handprobe embed` writes.
    QString csvPath = info.dir().filePath(info.completeBaseName() + QStringLiteral(".csv"));
    if (!QFileInfo::exists(csvPath))
        csvPath = info.dir().filePath(info.completeBaseName() + QStringLiteral(".index.csv"));
    QFile csv(csvPath);
    if (!csv.open(QIODevice::ReadOnly | QIODevice::Text))
        return set;
    QTextStream in(&csv);
    const QStringList header = splitCsv(in.readLine());
    QVector<QStringList> columns(header.size());
    qint64 line = 1;
    while (!in.atEnd()) {
        const QString text = in.readLine();
        ++line;
        if (text.isEmpty())
            continue;
        const QStringList cells = splitCsv(text);
        if (cells.size() != header.size())
            throw core::FileError(QFile::encodeName(csvPath).toStdString(),
                                  "line " + std::to_string(line) + ": " +
                                      std::to_string(cells.size()) + " cells, the header has " +
                                      std::to_string(header.size()));
        for (qsizetype c = 0; c < cells.size(); ++c)
            columns[c] << cells[c];
    }
    const qint64 csvRows = columns.isEmpty() ? 0 : columns[0].size();
    if (csvRows != set.rows)
        throw core::FileError(QFile::encodeName(csvPath).toStdString(),
                              std::to_string(csvRows) + " rows, the embeddings have " +
                                  std::to_string(set.rows));
    for (qsizetype c = 0; c < header.size(); ++c) {
        const QString name = header[c].trimmed();
        if (name == QLatin1String("image") || name == QLatin1String("file")) {
            for (const QString& p : columns[c])
                set.images << (p.isEmpty() ? QString()
                                           : QDir::cleanPath(info.dir().absoluteFilePath(p)));
        } else {
            set.columns << name;
            set.labels << columns[c];
        }
    }
    return set;
}

} // namespace hp::ui
