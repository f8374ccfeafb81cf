// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/heatmaps/graspselector.h"

#include "core/eval/gaobenchmark.h"

#include <QPainter>
#include <QPixmap>

#include <cmath>

namespace hp::ui {

QString graspName(int grasp)
{
    const std::string_view name = core::gaoGraspName(grasp);
    return QString::fromUtf8(name.data(), qsizetype(name.size()));
}

GraspFamily graspFamily(int grasp)
{
    const QString name = graspName(grasp);
    // Precision words first: "Palmar Pinch" and "Precision Sphere" are precision grasps.
    static const char* const precision[] = {"Pinch", "Tripod", "Quadpod", "Precision",
                                            "Tip",   "Pincer", "Writing"};
    static const char* const power[] = {"Diameter", "Wrap",       "Power",     "Hook",
                                        "Adducted", "Light Tool", "Prismatic", "Index Finger",
                                        "Palmar",   "Sphere",     "Distal",    "Ring"};
    for (const char* word : precision)
        if (name.contains(QLatin1String(word)))
            return GraspFamily::Precision;
    for (const char* word : power)
        if (name.contains(QLatin1String(word)))
            return GraspFamily::Power;
    return GraspFamily::Intermediate;
}

QIcon graspPictogram(int grasp)
{
    constexpr int kSize = 24;
    QPixmap pixmap(kSize, kSize);
    pixmap.fill(Qt::transparent);
    QPainter p(&pixmap);
    p.setRenderHint(QPainter::Antialiasing);
    const GraspFamily family = graspFamily(grasp);
    const QPointF centre(12, 12);
    const double radius = family == GraspFamily::Power          ? 7
                          : family == GraspFamily::Intermediate ? 5
                                                                : 3.5;
    p.setPen(QPen(QColor(90, 90, 90), 1));
    p.setBrush(QColor(200, 200, 210));
    p.drawEllipse(centre, radius, radius);
    const QColor hand(214, 120, 70);
    p.setPen(QPen(hand, 2.5, Qt::SolidLine, Qt::RoundCap));
    p.setBrush(hand);
    switch (family) {
    case GraspFamily::Power:
        p.setBrush(Qt::NoBrush);
        p.drawArc(QRectF(centre.x() - radius - 2, centre.y() - radius - 2, 2 * radius + 4,
                         2 * radius + 4),
                  30 * 16, 300 * 16);
        break;
    case GraspFamily::Intermediate:
        p.drawLine(QPointF(centre.x() - radius - 3, centre.y() - radius - 1),
                   QPointF(centre.x() + radius + 3, centre.y() - radius - 1));
        break;
    case GraspFamily::Precision: {
        // Tip count: 2 for pinches, 3 for tripods, 4 for quadpods.
        const QString name = graspName(grasp);
        const int tips =
            name.contains(QLatin1String("Quadpod"))                                       ? 4
            : name.contains(QLatin1String("Tripod")) || name.contains(QLatin1String("3")) ? 3
                                                                                          : 2;
        p.setPen(Qt::NoPen);
        for (int t = 0; t < tips; ++t) {
            const double angle = (t + 0.5) / tips * 2 * M_PI - M_PI / 2;
            p.drawEllipse(centre + QPointF(std::cos(angle), std::sin(angle)) * (radius + 2.5), 2,
                          2);
        }
        break;
    }
    }
    QFont font = p.font();
    font.setPixelSize(8);
    p.setFont(font);
    p.setPen(QColor(40, 40, 40));
    p.drawText(QRectF(0, 14, kSize, 10), Qt::AlignRight | Qt::AlignBottom, QString::number(grasp));
    return QIcon(pixmap);
}

GraspSelector::GraspSelector(QWidget* parent)
    : QComboBox(parent)
{
    setIconSize(QSize(24, 24));
    addItem(tr("Interaction region (ROI)"), 0);
    for (int g = 1; g <= core::kGaoGraspCount; ++g)
        addItem(graspPictogram(g), tr("%1  %2").arg(g, 2).arg(graspName(g)), g);
    setMaxVisibleItems(18);
    connect(this, &QComboBox::currentIndexChanged, this,
            [this](int) { Q_EMIT graspChanged(grasp()); });
}

int GraspSelector::grasp() const
{
    return currentData().toInt();
}

void GraspSelector::setGrasp(int grasp)
{
    const int index = findData(grasp);
    if (index >= 0)
        setCurrentIndex(index);
}

} // namespace hp::ui
