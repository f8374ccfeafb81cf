// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/video/overlaylegend.h"

#include <QCheckBox>
#include <QHBoxLayout>
#include <QIcon>
#include <QLabel>
#include <QPainter>
#include <QPixmap>
#include <QSlider>

#include <cmath>

namespace hp::ui {

QIcon swatch(const QColor& colour, int size)
{
    QPixmap pixmap(size, size);
    pixmap.fill(Qt::transparent);
    QPainter painter(&pixmap);
    painter.setPen(colour.darker(140));
    painter.setBrush(colour);
    painter.drawRect(0, 0, size - 1, size - 1);
    return QIcon(pixmap);
}

namespace {

/// Two colours side by side (left and right hand) in one icon.
QIcon pairSwatch(const QColor& a, const QColor& b, int size = 12)
{
    QPixmap pixmap(2 * size + 2, size);
    pixmap.fill(Qt::transparent);
    QPainter painter(&pixmap);
    painter.setPen(a.darker(140));
    painter.setBrush(a);
    painter.drawRect(0, 0, size - 1, size - 1);
    painter.setPen(b.darker(140));
    painter.setBrush(b);
    painter.drawRect(size + 2, 0, size - 1, size - 1);
    return QIcon(pixmap);
}

QCheckBox* layerBox(const QString& text, const QIcon& icon, const QString& tip, QWidget* parent)
{
    auto* box = new QCheckBox(text, parent);
    box->setIcon(icon);
    box->setChecked(true);
    box->setToolTip(tip);
    box->setFocusPolicy(Qt::NoFocus); // keys belong to the video (Space plays)
    return box;
}

} // namespace

OverlayLegend::OverlayLegend(QWidget* parent)
    : CollapsingRow(parent)
    , m_hands(
          layerBox(tr("Hands"),
                   pairSwatch(sideColor(core::HandSide::Left), sideColor(core::HandSide::Right)),
                   tr("Hand boxes: left blue, right orange, with contact state and score"), this))
    , m_objects(layerBox(tr("Objects"), swatch(objectColor()), tr("Object boxes with score"), this))
    , m_links(layerBox(tr("Links"), swatch(sideColor(core::HandSide::Left)),
                       tr("Hand → object: from the hand along its offset to the matched object "
                          "(hands touching a portable or stationary object)"),
                       this))
    , m_tracks(layerBox(tr("Track ids"), swatch(trackColor()),
                        tr("Mined object tracks: the track id on each tracked box"), this))
    , m_threshold(new QSlider(Qt::Horizontal, this))
    , m_thresholdValue(new QLabel(this))
{
    m_hands->setObjectName(QStringLiteral("legendHands"));
    m_objects->setObjectName(QStringLiteral("legendObjects"));
    m_links->setObjectName(QStringLiteral("legendLinks"));
    m_tracks->setObjectName(QStringLiteral("legendTracks"));
    m_threshold->setRange(0, 100);
    m_threshold->setFixedWidth(110);
    m_threshold->setFocusPolicy(Qt::NoFocus);
    m_threshold->setToolTip(tr("Boxes with a lower score are not drawn"));
    m_thresholdValue->setMinimumWidth(
        m_thresholdValue->fontMetrics().horizontalAdvance(QStringLiteral("≥ 0.00")));

    layout()->setContentsMargins(6, 2, 6, 2);
    layout()->setSpacing(10);
    enum Priority { Always = 0, Slider = 1, Caption = 2, Key = 3 };
    for (QCheckBox* box : {m_hands, m_objects, m_links, m_tracks})
        addWidget(box, Always);
    addWidget(new QLabel(tr("Score"), this), Caption, 8);
    addWidget(m_threshold, Slider);
    addWidget(m_thresholdValue, Caption);
    // The state key shows whole or not at all.
    auto* key = new QWidget(this);
    auto* keyLayout = new QHBoxLayout(key);
    keyLayout->setContentsMargins(0, 0, 0, 0);
    keyLayout->setSpacing(10);
    for (auto state :
         {core::HandState::NoContact, core::HandState::SelfContact, core::HandState::AnotherPerson,
          core::HandState::PortableObject, core::HandState::StationaryObject}) {
        auto* chip = new QLabel(key);
        chip->setPixmap(swatch(contactColor(state), 10).pixmap(10, 10));
        auto* text = new QLabel(contactLabel(state), key);
        text->setStyleSheet(QStringLiteral("color: palette(dark);"));
        keyLayout->addWidget(chip);
        keyLayout->addWidget(text);
    }
    addWidget(key, Key, 8);
    addStretch();

    setOptions(OverlayOptions{});
    for (QCheckBox* box : {m_hands, m_objects, m_links, m_tracks})
        connect(box, &QCheckBox::toggled, this, &OverlayLegend::emitChanged);
    connect(m_threshold, &QSlider::valueChanged, this, &OverlayLegend::emitChanged);
}

OverlayOptions OverlayLegend::options() const
{
    OverlayOptions options;
    options.hands = m_hands->isChecked();
    options.objects = m_objects->isChecked();
    options.links = m_links->isChecked();
    options.trackIds = m_tracks->isChecked();
    options.minScore = m_threshold->value() / 100.0;
    return options;
}

void OverlayLegend::setOptions(const OverlayOptions& options)
{
    const QSignalBlocker blocks[] = {QSignalBlocker(m_hands), QSignalBlocker(m_objects),
                                     QSignalBlocker(m_links), QSignalBlocker(m_tracks),
                                     QSignalBlocker(m_threshold)};
    m_hands->setChecked(options.hands);
    m_objects->setChecked(options.objects);
    m_links->setChecked(options.links);
    m_tracks->setChecked(options.trackIds);
    m_threshold->setValue(int(std::lround(options.minScore * 100)));
    m_thresholdValue->setText(QStringLiteral("≥ %1").arg(options.minScore, 0, 'f', 2));
}

QCheckBox* OverlayLegend::toggle(const QString& layer) const
{
    if (layer == QLatin1String("hands"))
        return m_hands;
    if (layer == QLatin1String("objects"))
        return m_objects;
    if (layer == QLatin1String("links"))
        return m_links;
    if (layer == QLatin1String("tracks"))
        return m_tracks;
    return nullptr;
}

void OverlayLegend::emitChanged()
{
    const OverlayOptions current = options();
    m_thresholdValue->setText(QStringLiteral("≥ %1").arg(current.minScore, 0, 'f', 2));
    Q_EMIT optionsChanged(current);
}

} // namespace hp::ui
