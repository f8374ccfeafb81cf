// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/synth/renderer.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace hp::core {

namespace {

constexpr int kShift = 4; // sub-pixel bits for OpenCV drawing
constexpr double kOne = 1 << kShift;

cv::Scalar scalar(Color c)
{
    return {double(c.b), double(c.g), double(c.r)};
}

/// Smooth noise in [0,1]: a random grid of `cellsX` x `cellsY` values, interpolated
/// bicubically to `size`.
cv::Mat valueNoise(cv::Size size, int cellsX, int cellsY, Rng& rng)
{
    cv::Mat grid(cellsY + 3, cellsX + 3, CV_32F);
    for (int y = 0; y < grid.rows; ++y)
        for (int x = 0; x < grid.cols; ++x)
            grid.at<float>(y, x) = float(rng.uniform());
    cv::Mat out;
    cv::resize(grid, out, size, 0, 0, cv::INTER_CUBIC);
    return out;
}

/// Maps world points to output pixels for one camera position.
class Painter {
public:
    Painter(cv::Mat& target, Vec2 camera, double sx, double sy, int lineType)
        : m_target(target)
        , m_camera(camera)
        , m_sx(sx)
        , m_sy(sy)
        , m_lineType(lineType)
    {
    }

    void draw(const Primitive& p, const cv::Scalar& color)
    {
        if (p.points.empty())
            return;
        m_points.clear();
        int minX = 1 << 30;
        int minY = 1 << 30;
        int maxX = -(1 << 30);
        int maxY = -(1 << 30);
        for (const Vec2& v : p.points) {
            const int x = int(std::lround((v.x - m_camera.x) * m_sx * kOne));
            const int y = int(std::lround((v.y - m_camera.y) * m_sy * kOne));
            m_points.emplace_back(x, y);
            minX = std::min(minX, x);
            minY = std::min(minY, y);
            maxX = std::max(maxX, x);
            maxY = std::max(maxY, y);
        }
        const int thickness =
            p.thickness > 0 ? std::max(1, int(std::lround(p.thickness * (m_sx + m_sy) / 2))) : 0;
        const int pad = int((thickness + 2) * kOne);
        if (maxX + pad < 0 || maxY + pad < 0 || minX - pad > m_target.cols * kOne ||
            minY - pad > m_target.rows * kOne)
            return; // outside the view
        const cv::Point* pts = m_points.data();
        const int n = int(m_points.size());
        if (p.thickness > 0)
            cv::polylines(m_target, &pts, &n, 1, false, color, thickness, m_lineType, kShift);
        else if (n >= 3)
            cv::fillPoly(m_target, &pts, &n, 1, color, m_lineType, kShift);
    }

    void draw(const Shape& shape)
    {
        for (const Primitive& p : shape)
            draw(p, scalar(p.color));
    }

private:
    cv::Mat& m_target;
    Vec2 m_camera;
    double m_sx;
    double m_sy;
    int m_lineType;
    std::vector<cv::Point> m_points;
};

void paintWall(const Kitchen& k, cv::Mat& canvas, double sx, double sy, Rng& rng)
{
    const int counterTop = int(std::lround(k.counterBack * sy));
    canvas(cv::Rect(0, 0, canvas.cols, counterTop)).setTo(scalar(k.grout));
    const double tw = k.tile * sx;
    const double th = k.tile * sy;
    const double grout = std::max(1.0, 0.9 * sx);
    for (double y = 0; y < counterTop; y += th) {
        for (double x = 0; x < canvas.cols; x += tw) {
            const Color c = k.wall.scaled(rng.uniform(0.95, 1.04));
            const cv::Rect r(int(x + grout / 2), int(y + grout / 2), int(tw - grout),
                             int(th - grout));
            cv::rectangle(canvas, r & cv::Rect(0, 0, canvas.cols, counterTop), scalar(c),
                          cv::FILLED);
        }
    }
}

void paintCounter(const Kitchen& k, cv::Mat& canvas, double sx, double sy, Rng& rng)
{
    const int top = int(std::lround(k.counterBack * sy));
    const int bottom = int(std::lround(k.counterFront * sy));
    const int right = int(std::lround(k.counterRight * sx));
    const cv::Rect area(0, top, right, bottom - top);
    cv::Mat surface = canvas(area);
    // Wood: streaks along x; stone: fine speckles over a cloudy base.
    // Cell counts follow world units, so every output size shows the same pattern.
    const int depth = int((k.counterFront - k.counterBack) / 3);
    cv::Mat grain = k.counterStyle == 1
                        ? valueNoise(area.size(), 10, depth, rng)
                        : valueNoise(area.size(), int(k.counterRight / 3), depth, rng);
    const cv::Mat cloud = valueNoise(area.size(), 12, 4, rng);
    const double amount = k.counterStyle == 1 ? 0.22 : 0.28;
    for (int y = 0; y < surface.rows; ++y) {
        auto* row = surface.ptr<cv::Vec3b>(y);
        const float* g = grain.ptr<float>(y);
        const float* c = cloud.ptr<float>(y);
        for (int x = 0; x < surface.cols; ++x) {
            const double f = 1 + amount * (g[x] - 0.5) + 0.12 * (c[x] - 0.5);
            row[x] = {cv::saturate_cast<uchar>(k.counter.b * f),
                      cv::saturate_cast<uchar>(k.counter.g * f),
                      cv::saturate_cast<uchar>(k.counter.r * f)};
        }
    }
    // Back edge shadow and the lighter front edge of the worktop.
    cv::rectangle(canvas, cv::Rect(0, top, right, std::max(1, int(3 * sy))),
                  scalar(k.counter.scaled(0.7)), cv::FILLED);
    cv::rectangle(canvas, cv::Rect(0, bottom, right, std::max(1, int(6 * sy))),
                  scalar(k.counter.scaled(1.15)), cv::FILLED);
    // Below the worktop: the cabinet carcass, darker in the gaps between fronts.
    const int carcass = bottom + std::max(1, int(6 * sy));
    cv::rectangle(canvas, cv::Rect(0, carcass, right, canvas.rows - carcass),
                  scalar(k.cabinet.scaled(0.62)), cv::FILLED);
    if (right < canvas.cols) // beside the fridge: a dark gap to the wall
        cv::rectangle(canvas, cv::Rect(right, top, canvas.cols - right, canvas.rows - top),
                      scalar(k.wall.scaled(0.45)), cv::FILLED);
}

/// Soft, fixed light falloff over the whole world (the room's lighting).
void light(cv::Mat& canvas, Rng& rng)
{
    cv::Mat shade = valueNoise(canvas.size(), 3, 2, rng);
    cv::Mat gain;
    shade.convertTo(gain, CV_32F, 0.25, 0.85);
    for (int y = 0; y < canvas.rows; ++y) {
        auto* row = canvas.ptr<cv::Vec3b>(y);
        const float* g = gain.ptr<float>(y);
        const float top = 1.05f - 0.12f * float(y) / float(canvas.rows);
        for (int x = 0; x < canvas.cols; ++x) {
            const float f = g[x] * top;
            row[x] = {cv::saturate_cast<uchar>(row[x][0] * f),
                      cv::saturate_cast<uchar>(row[x][1] * f),
                      cv::saturate_cast<uchar>(row[x][2] * f)};
        }
    }
}

} // namespace

Renderer::Renderer(const Scene& scene, int width, int height)
    : m_width(width)
    , m_height(height)
    , m_sx(width / kViewWidth)
    , m_sy(height / kViewHeight)
{
    if (width < 16 || height < 16 || width > 8192 || height > 8192)
        throw InvalidArgument("size",
                              str("renderer needs 16..8192 pixels, not ", width, "x", height));
    const Kitchen& k = scene.kitchen();
    m_background =
        cv::Mat(int(std::ceil(k.height * m_sy)) + 2, int(std::ceil(k.width * m_sx)) + 2, CV_8UC3);
    Rng rng(k.textureSeed);
    paintWall(k, m_background, m_sx, m_sy, rng);
    paintCounter(k, m_background, m_sx, m_sy, rng);
    Painter painter(m_background, {0, 0}, m_sx, m_sy, cv::LINE_AA);
    painter.draw(k.decor);
    m_decor = k.decor;
    for (const SceneObject& o : scene.objects())
        m_portable.push_back(!isStationary(o.category));
    light(m_background, rng);
}

cv::Point Renderer::pixelShift(const SceneFrame& frame) const
{
    const int x = int(std::lround(frame.camera.x * m_sx));
    const int y = int(std::lround(frame.camera.y * m_sy));
    return {std::clamp(x, 0, m_background.cols - m_width),
            std::clamp(y, 0, m_background.rows - m_height)};
}

void Renderer::render(const SceneFrame& frame, cv::Mat& out) const
{
    out.create(m_height, m_width, CV_8UC3);
    // The view snaps to whole output pixels: a plain copy of the background instead of a
    // resampling, and objects drawn with the same snapped camera line up with it exactly.
    // The truth keeps the exact camera; they differ by at most half a pixel.
    const cv::Point shift = pixelShift(frame);
    m_background(cv::Rect(shift.x, shift.y, m_width, m_height)).copyTo(out);
    const Vec2 camera{shift.x / m_sx, shift.y / m_sy};
    Painter painter(out, camera, m_sx, m_sy, cv::LINE_AA);
    for (const int id : frame.drawOrder)
        painter.draw(frame.objects[std::size_t(id)].shape);
    for (const HandFrame& hand : frame.hands)
        painter.draw(hand.shape);
    if (std::abs(frame.exposure - 1) > 1e-3)
        out.convertTo(out, -1, frame.exposure, 0);
}

void Renderer::roiMask(const SceneFrame& frame, int objectId, RoiExtent extent, cv::Mat& out) const
{
    out.create(m_height, m_width, CV_8UC1);
    out.setTo(0);
    // Hard edges: a mask holds exact labels, not blends. Same snapped camera as render().
    const cv::Point shift = pixelShift(frame);
    Painter painter(out, {shift.x / m_sx, shift.y / m_sy}, m_sx, m_sy, cv::LINE_8);
    // The handles and knobs of the closed decor fronts are regions too (annotators mark every
    // place a hand would use), but belong to no object's mask.
    if (objectId < 0)
        for (const Primitive& p : m_decor)
            if (p.region)
                painter.draw(p, cv::Scalar(255));
    for (const int id : frame.drawOrder) {
        const bool wanted = objectId < 0 || objectId == id;
        const bool portable = m_portable[std::size_t(id)];
        for (const Primitive& p : frame.objects[std::size_t(id)].shape)
            painter.draw(p, cv::Scalar(wanted && isRoiRegion(p, portable, extent) ? 255 : 0));
    }
    for (const HandFrame& hand : frame.hands)
        for (const Primitive& p : hand.shape)
            painter.draw(p, cv::Scalar(128));
}

} // namespace hp::core
