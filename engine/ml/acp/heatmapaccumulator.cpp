// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/acp/heatmapaccumulator.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace hp::ml {

PasteArea pasteArea(const core::Box& square, int imageWidth, int imageHeight) noexcept
{
    PasteArea a;
    a.left = int(std::floor(square.left));
    a.top = int(std::floor(square.top));
    a.width = int(std::floor(square.right)) - a.left;
    a.height = int(std::floor(square.bottom)) - a.top;
    if (a.width <= 0 || a.height <= 0)
        return a;
    a.inside = cv::Rect(a.left, a.top, a.width, a.height) & cv::Rect(0, 0, imageWidth, imageHeight);
    return a;
}

RoiAccumulator::RoiAccumulator(int width, int height)
    : m_sum(height, width, CV_32FC1, cv::Scalar(0))
    , m_count(height, width, CV_32FC1, cv::Scalar(0))
{
}

void RoiAccumulator::add(const core::Box& square, std::span<const float> map, int side)
{
    if (map.size() != std::size_t(side) * std::size_t(side))
        throw core::InvalidArgument("map", core::str("expected ", side, "x", side, " values"));
    const PasteArea a = pasteArea(square, width(), height());
    if (a.inside.empty())
        return;
    const cv::Mat source(side, side, CV_32FC1, const_cast<float*>(map.data()));
    cv::Mat resized;
    if (a.width == side && a.height == side)
        resized = source;
    else
        cv::resize(source, resized, {a.width, a.height}, 0, 0, cv::INTER_LINEAR);
    const cv::Rect local(a.inside.x - a.left, a.inside.y - a.top, a.inside.width, a.inside.height);
    m_sum(a.inside) += resized(local);
    m_count(a.inside) += 1.0;
}

void RoiAccumulator::addSums(const cv::Mat& sum, const cv::Mat& count)
{
    if (sum.size() != m_sum.size() || count.size() != m_count.size() || sum.type() != CV_32FC1 ||
        count.type() != CV_32FC1)
        throw core::InvalidArgument("sums", "size or type differs from the accumulator");
    m_sum += sum;
    m_count += count;
}

cv::Mat RoiAccumulator::heatmap(const cv::Mat* image, double eps) const
{
    cv::Mat out;
    cv::divide(m_sum, m_count + eps, out);
    if (image) {
        if (image->size() != m_sum.size() || image->type() != CV_8UC3)
            throw core::InvalidArgument("image", "must be the accumulator's size, 8-bit RGB");
        cv::Mat red;
        cv::extractChannel(*image, red, 0);
        out.setTo(0, red == 0);
    }
    return out;
}

double RoiAccumulator::coverage() const
{
    return m_count.empty() ? 0.0 : double(cv::countNonZero(m_count)) / double(m_count.total());
}

GraspAccumulator::GraspAccumulator(int width, int height, int classes)
    : m_width(width)
    , m_height(height)
    , m_classes(classes)
    , m_diff(std::size_t(height) * std::size_t(width + 1) * std::size_t(classes), 0.0f)
    , m_countDiff(std::size_t(height) * std::size_t(width + 1), 0.0f)
{
}

void GraspAccumulator::add(const core::Box& square, std::span<const float> scores)
{
    if (scores.size() != std::size_t(m_classes))
        throw core::InvalidArgument("scores", core::str("expected ", m_classes, " values"));
    const PasteArea a = pasteArea(square, m_width, m_height);
    if (a.inside.empty())
        return;
    const std::size_t stride = std::size_t(m_width + 1);
    for (int y = a.inside.y; y < a.inside.y + a.inside.height; ++y) {
        const std::size_t row = std::size_t(y) * stride;
        float* begin = &m_diff[(row + std::size_t(a.inside.x)) * std::size_t(m_classes)];
        float* end =
            &m_diff[(row + std::size_t(a.inside.x + a.inside.width)) * std::size_t(m_classes)];
        for (int c = 0; c < m_classes; ++c) {
            begin[c] += scores[std::size_t(c)];
            end[c] -= scores[std::size_t(c)];
        }
        m_countDiff[row + std::size_t(a.inside.x)] += 1;
        m_countDiff[row + std::size_t(a.inside.x + a.inside.width)] -= 1;
    }
}

std::vector<float> GraspAccumulator::average(double eps) const
{
    std::vector<float> out(std::size_t(m_height) * std::size_t(m_width) * std::size_t(m_classes));
    std::vector<double> running(static_cast<std::size_t>(m_classes));
    const std::size_t stride = std::size_t(m_width + 1);
    for (int y = 0; y < m_height; ++y) {
        std::fill(running.begin(), running.end(), 0.0);
        double count = 0;
        for (int x = 0; x < m_width; ++x) {
            const std::size_t cell = std::size_t(y) * stride + std::size_t(x);
            count += m_countDiff[cell];
            float* dst = &out[(std::size_t(y) * std::size_t(m_width) + std::size_t(x)) *
                              std::size_t(m_classes)];
            const float* diff = &m_diff[cell * std::size_t(m_classes)];
            const double denominator = std::max(count, 0.0) + eps;
            for (int c = 0; c < m_classes; ++c) {
                running[std::size_t(c)] += diff[c];
                dst[c] = count > 0.5 ? float(running[std::size_t(c)] / denominator) : 0.0f;
            }
        }
    }
    return out;
}

std::vector<float> affordanceMaps(const cv::Mat& roi, std::span<const float> grasp, int classes)
{
    if (roi.type() != CV_32FC1 || grasp.size() != roi.total() * std::size_t(classes))
        throw core::InvalidArgument("affordance", "ROI and grasp maps differ in size");
    std::vector<float> out(grasp.size());
    std::size_t i = 0;
    for (int y = 0; y < roi.rows; ++y) {
        const float* r = roi.ptr<float>(y);
        for (int x = 0; x < roi.cols; ++x)
            for (int c = 0; c < classes; ++c, ++i)
                out[i] = r[x] * grasp[i];
    }
    return out;
}

cv::Mat heatmapToGray8(const cv::Mat& map)
{
    cv::Mat out(map.size(), CV_8UC1);
    for (int y = 0; y < map.rows; ++y) {
        const float* src = map.ptr<float>(y);
        std::uint8_t* dst = out.ptr<std::uint8_t>(y);
        for (int x = 0; x < map.cols; ++x)
            dst[x] = std::uint8_t(std::clamp(src[x], 0.0f, 1.0f) * 255.0f);
    }
    return out;
}

} // namespace hp::ml

namespace hp::ml {

HandRegionFilter::HandRegionFilter(const cv::Mat& mask)
{
    if (mask.type() != CV_8UC1)
        throw core::InvalidArgument("hand mask", "expected an 8-bit greyscale mask");
    cv::Mat hands = mask == 128;
    hands /= 255;
    cv::integral(hands, m_integral, CV_32S);
}

bool HandRegionFilter::touchesHand(const core::Box& context) const
{
    // Pillow's crop rounds the box half to even; outside the image it pads with 0 (no hand).
    const auto round = [](double v) { return int(std::nearbyint(v)); };
    const int w = m_integral.cols - 1, h = m_integral.rows - 1;
    const int l = std::clamp(round(context.left), 0, w), r = std::clamp(round(context.right), 0, w);
    const int t = std::clamp(round(context.top), 0, h), b = std::clamp(round(context.bottom), 0, h);
    if (r <= l || b <= t)
        return false;
    const int sum = m_integral.at<int>(b, r) - m_integral.at<int>(t, r) - m_integral.at<int>(b, l) +
                    m_integral.at<int>(t, l);
    return sum > 0;
}

} // namespace hp::ml
