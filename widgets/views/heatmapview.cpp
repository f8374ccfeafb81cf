// SPDX-License-Identifier: GPL-3.0-or-later
#include "widgets/views/heatmapview.h"

#include "core/io/npy.h"
#include "widgets/common/projectsession.h"
#include "widgets/heatmaps/colormap.h"
#include "widgets/heatmaps/graspselector.h"
#include "widgets/heatmaps/heatmapcanvas.h"

#include <QComboBox>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QImageReader>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QVBoxLayout>

#include <cmath>

namespace hp::ui {

HeatmapView::HeatmapView(ProjectSession&, QWidget* parent)
    : QWidget(parent)
    , m_canvas(new HeatmapCanvas(this))
    , m_grasp(new GraspSelector(this))
    , m_colormap(new QComboBox(this))
    , m_compare(new QComboBox(this))
    , m_opacity(new QSlider(Qt::Horizontal, this))
    , m_threshold(new QSlider(Qt::Horizontal, this))
    , m_value(new QLabel(this))
{
    auto* openImage = new QPushButton(tr("Image…"), this);
    auto* openA = new QPushButton(tr("Map A…"), this);
    auto* openB = new QPushButton(tr("Map B…"), this);
    openA->setToolTip(tr("A heatmap .npy from `handprobe infer` (H×W or H×W×33) or an 8-bit PNG"));
    openB->setToolTip(tr("A second checkpoint's map, or the EPIC-ROI ground truth PNG"));
    m_colormap->addItems(colormapNames());
    m_compare->addItems({tr("A only"), tr("Swipe A | B"), tr("Side by side")});
    m_opacity->setRange(0, 100);
    m_opacity->setValue(60);
    m_opacity->setMaximumWidth(120);
    m_opacity->setToolTip(tr("Opacity of the overlay"));
    m_threshold->setRange(0, 100);
    m_threshold->setValue(5); // near-zero values stay transparent, so the frame shows
    m_threshold->setMaximumWidth(120);
    m_threshold->setToolTip(tr("Values below this share of the range are not drawn"));
    m_value->setMinimumWidth(160);

    auto* bar = new QHBoxLayout;
    bar->addWidget(openImage);
    bar->addWidget(openA);
    bar->addWidget(openB);
    m_grasp->setMaximumWidth(280);
    bar->addWidget(m_grasp);
    bar->addWidget(m_colormap);
    bar->addWidget(m_compare);
    bar->addWidget(new QLabel(tr("Opacity"), this));
    bar->addWidget(m_opacity);
    bar->addWidget(new QLabel(tr("Threshold"), this));
    bar->addWidget(m_threshold);
    auto* layout = new QVBoxLayout(this);
    bar->addStretch(1);
    layout->addLayout(bar);
    layout->addWidget(m_canvas, 1);
    layout->addWidget(m_value);

    const auto choose = [this](int layer) {
        const QString file = QFileDialog::getOpenFileName(this, tr("Open heatmap"), QString(),
                                                          tr("Heatmaps (*.npy *.png)"));
        QString error;
        if (!file.isEmpty() && !openMap(layer, file, &error))
            m_value->setText(error);
    };
    connect(openA, &QPushButton::clicked, this, [choose] { choose(0); });
    connect(openB, &QPushButton::clicked, this, [choose] { choose(1); });
    connect(openImage, &QPushButton::clicked, this, [this] {
        const QString file = QFileDialog::getOpenFileName(this, tr("Open image"), QString(),
                                                          tr("Images (*.png *.jpg *.jpeg)"));
        QString error;
        if (!file.isEmpty() && !this->openImage(file, &error))
            m_value->setText(error);
    });
    connect(m_grasp, &GraspSelector::graspChanged, this, &HeatmapView::showChannel);
    connect(m_colormap, &QComboBox::currentIndexChanged, this, &HeatmapView::applyStyle);
    connect(m_opacity, &QSlider::valueChanged, this, &HeatmapView::applyStyle);
    connect(m_threshold, &QSlider::valueChanged, this, &HeatmapView::applyStyle);
    connect(m_compare, &QComboBox::currentIndexChanged, this,
            [this](int index) { m_canvas->setCompare(HeatmapCanvas::Compare(index)); });
    connect(m_canvas, &HeatmapCanvas::hovered, this, [this](QPointF p, int layer, double value) {
        m_value->setText(std::isnan(value)
                             ? tr("(%1, %2) %3: no value")
                                   .arg(int(p.x()))
                                   .arg(int(p.y()))
                                   .arg(layer ? QStringLiteral("B") : QStringLiteral("A"))
                             : tr("(%1, %2) %3: %4")
                                   .arg(int(p.x()))
                                   .arg(int(p.y()))
                                   .arg(layer ? QStringLiteral("B") : QStringLiteral("A"))
                                   .arg(value, 0, 'f', 3));
    });
    applyStyle();
}

bool HeatmapView::openImage(const QString& path, QString* error)
{
    QImageReader reader(path);
    const QImage image = reader.read();
    if (image.isNull()) {
        if (error)
            *error = QStringLiteral("%1: %2").arg(path, reader.errorString());
        return false;
    }
    m_canvas->setFrame(image);
    return true;
}

bool HeatmapView::openMap(int layer, const QString& path, QString* error)
{
    std::vector<HeatmapImage> channels;
    const QString caption = QFileInfo(path).fileName();
    try {
        if (path.endsWith(QLatin1String(".png"), Qt::CaseInsensitive)) {
            const QImage grey = QImage(path).convertToFormat(QImage::Format_Grayscale8);
            if (grey.isNull())
                throw std::runtime_error(
                    QStringLiteral("%1: not a readable PNG").arg(path).toStdString());
            HeatmapImage h{grey.width(), grey.height(), {}};
            h.values.reserve(std::size_t(h.width) * std::size_t(h.height));
            for (int y = 0; y < h.height; ++y)
                for (int x = 0; x < h.width; ++x)
                    h.values.push_back(grey.constScanLine(y)[x] / 255.0f);
            channels.push_back(std::move(h));
        } else {
            const core::NdArray a = core::readNpy(QFile::encodeName(path).toStdString());
            if ((a.shape.size() != 2 && a.shape.size() != 3) || a.dtype != core::DType::Float32)
                throw std::runtime_error(QStringLiteral("%1: expected float32 H×W or H×W×C, got %2")
                                             .arg(path, QString::fromStdString(a.shapeText()))
                                             .toStdString());
            const int h = int(a.shape[0]), w = int(a.shape[1]);
            const int c = a.shape.size() == 3 ? int(a.shape[2]) : 1;
            const auto v = a.values<float>();
            for (int ch = 0; ch < c; ++ch) {
                HeatmapImage plane{w, h, std::vector<float>(std::size_t(w) * std::size_t(h))};
                for (std::size_t i = 0; i < plane.values.size(); ++i)
                    plane.values[i] = v[i * std::size_t(c) + std::size_t(ch)];
                channels.push_back(std::move(plane));
            }
        }
    } catch (const std::exception& e) {
        if (error)
            *error = QString::fromUtf8(e.what());
        return false;
    }
    setMap(layer, std::move(channels), caption);
    return true;
}

void HeatmapView::setMap(int layer, std::vector<HeatmapImage> channels, const QString& caption)
{
    m_maps[std::size_t(layer)] = std::move(channels);
    m_captions[std::size_t(layer)] = caption;
    showChannel();
}

void HeatmapView::showChannel()
{
    // ROI maps have one channel; grasp and affordance maps 33 (channel g - 1 for grasp g).
    const int grasp = m_grasp->grasp();
    for (int layer = 0; layer < 2; ++layer) {
        const auto& maps = m_maps[std::size_t(layer)];
        const std::size_t channel = maps.size() > 1 ? std::size_t(std::max(0, grasp - 1)) : 0;
        m_canvas->setHeatmap(layer, channel < maps.size() ? maps[channel] : HeatmapImage{},
                             m_captions[std::size_t(layer)]);
    }
}

void HeatmapView::applyStyle()
{
    OverlayStyle style;
    style.colormap = parseColormap(m_colormap->currentText()).value_or(Colormap::Viridis);
    style.opacity = m_opacity->value() / 100.0;
    style.threshold = m_threshold->value() / 100.0;
    m_canvas->setOverlayStyle(style);
}

} // namespace hp::ui
