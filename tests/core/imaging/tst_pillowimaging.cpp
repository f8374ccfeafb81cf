// SPDX-License-Identifier: GPL-3.0-or-later
// Pillow-exact resampling, blur, crop and PNG decoding, compared pixel by pixel with Debian's
// python3-pil (skipped when /usr/bin/python3 or Pillow is missing). Exact equality throughout.
#include "core/base/error.h"
#include "core/imaging/pillowblur.h"
#include "core/imaging/pillowresample.h"
#include "core/imaging/pngreader.h"

#include "testsupport.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>

using namespace hp::core;
namespace fs = std::filesystem;

namespace {

constexpr const char* kPython = "/usr/bin/python3";

cv::Mat randomImage(int w, int h, int channels, int seed)
{
    cv::Mat m(h, w, CV_8UC(channels));
    cv::RNG rng(seed);
    rng.fill(m, cv::RNG::UNIFORM, 0, 256);
    return m;
}

/// Smooth ramps and waves, like a heatmap: most Lanczos sums land away from the clip limits.
cv::Mat smoothImage(int w, int h, int channels)
{
    cv::Mat m(h, w, CV_8UC(channels));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < channels; ++c) {
                const double v = 128 + 90 * std::sin(x / (37.0 + 5 * c)) * std::cos(y / 23.0) +
                                 30 * std::sin((x + y) / 101.0);
                m.ptr<unsigned char>(y)[x * channels + c] =
                    static_cast<unsigned char>(std::clamp(v, 0.0, 255.0));
            }
    return m;
}

/// Hard 0/255 edges (a mask): the worst case for ringing and clipping.
cv::Mat edgeImage(int w, int h)
{
    cv::Mat m(h, w, CV_8UC1, cv::Scalar(0));
    cv::rectangle(m, cv::Rect(w / 5, h / 4, w / 3, h / 3), cv::Scalar(255), cv::FILLED);
    cv::circle(m, cv::Point(w * 3 / 4, h / 2), h / 5, cv::Scalar(255), cv::FILLED);
    return m;
}

struct Case {
    QString name;
    std::function<cv::Mat()> input;
    QJsonObject op;                              // what pillow_reference.py does
    std::function<cv::Mat(const cv::Mat&)> ours; // the same with hp::core
};

QJsonObject resizeOp(int w, int h, const char* filter)
{
    return {{"op", "resize"}, {"size", QJsonArray{w, h}}, {"filter", filter}};
}

PillowFilter filterNamed(const QString& name)
{
    static const std::map<QString, PillowFilter> filters = {
        {"nearest", PillowFilter::Nearest},   {"box", PillowFilter::Box},
        {"bilinear", PillowFilter::Bilinear}, {"hamming", PillowFilter::Hamming},
        {"bicubic", PillowFilter::Bicubic},   {"lanczos", PillowFilter::Lanczos}};
    return filters.at(name);
}

Case resizeCase(QString name, std::function<cv::Mat()> input, int w, int h, const char* filter)
{
    const PillowFilter f = filterNamed(filter);
    return {std::move(name), std::move(input), resizeOp(w, h, filter),
            [=](const cv::Mat& m) { return pillowResize(m, cv::Size(w, h), f); }};
}

std::vector<Case> cases()
{
    std::vector<Case> out;
    // EPIC-ROI: predictions of any size to 384x216 with ANTIALIAS (= LANCZOS).
    out.push_back(resizeCase(
        "lanczos random 1920x1080 to 384x216", [] { return randomImage(1920, 1080, 1, 1); }, 384,
        216, "lanczos"));
    out.push_back(resizeCase(
        "lanczos smooth 1920x1080 to 384x216", [] { return smoothImage(1920, 1080, 1); }, 384, 216,
        "lanczos"));
    out.push_back(resizeCase(
        "lanczos edges 1920x1080 to 384x216", [] { return edgeImage(1920, 1080); }, 384, 216,
        "lanczos"));
    out.push_back(resizeCase(
        "lanczos random 1280x720 to 384x216", [] { return randomImage(1280, 720, 1, 2); }, 384, 216,
        "lanczos"));
    out.push_back(resizeCase(
        "lanczos random 1920x1440 to 384x216", [] { return randomImage(1920, 1440, 1, 3); }, 384,
        216, "lanczos"));
    out.push_back(resizeCase(
        "lanczos odd 641x359 to 128x128", [] { return randomImage(641, 359, 1, 4); }, 128, 128,
        "lanczos"));
    out.push_back(resizeCase(
        "lanczos upscale 97x55 to 384x216", [] { return randomImage(97, 55, 1, 5); }, 384, 216,
        "lanczos"));
    out.push_back(resizeCase(
        "lanczos width only 500x100 to 123x100", [] { return randomImage(500, 100, 1, 6); }, 123,
        100, "lanczos"));
    out.push_back(resizeCase(
        "lanczos height only 100x500 to 100x77", [] { return randomImage(100, 500, 1, 7); }, 100,
        77, "lanczos"));
    out.push_back(resizeCase(
        "lanczos rgb 456x256 to 128x128", [] { return randomImage(456, 256, 3, 8); }, 128, 128,
        "lanczos"));
    out.push_back(resizeCase(
        "lanczos rgb crop 181x181 to 128x128", [] { return smoothImage(181, 181, 3); }, 128, 128,
        "lanczos"));
    // The multi-channel passes one at a time, and the hand-track crops' BICUBIC upscale.
    out.push_back(resizeCase(
        "lanczos rgb width only 300x90 to 128x90", [] { return randomImage(300, 90, 3, 40); }, 128,
        90, "lanczos"));
    out.push_back(resizeCase(
        "lanczos rgb height only 70x300 to 70x128", [] { return randomImage(70, 300, 3, 41); }, 70,
        128, "lanczos"));
    out.push_back(resizeCase(
        "bicubic rgb up 37x23 to 128x128", [] { return randomImage(37, 23, 3, 42); }, 128, 128,
        "bicubic"));
    for (const char* f : {"box", "bilinear", "hamming", "bicubic"}) {
        out.push_back(resizeCase(
            QStringLiteral("%1 down 300x200 to 77x51").arg(f),
            [] { return randomImage(300, 200, 1, 9); }, 77, 51, f));
        out.push_back(resizeCase(
            QStringLiteral("%1 up 60x40 to 601x333").arg(f),
            [] { return randomImage(60, 40, 1, 10); }, 601, 333, f));
        out.push_back(resizeCase(
            QStringLiteral("%1 rgb 256x256 to 128x128").arg(f),
            [] { return randomImage(256, 256, 3, 11); }, 128, 128, f));
    }
    // NEAREST: EPIC-ROI ground truth and GAO masks.
    out.push_back(resizeCase(
        "nearest 1920x1080 to 384x216", [] { return randomImage(1920, 1080, 1, 12); }, 384, 216,
        "nearest"));
    out.push_back(resizeCase(
        "nearest 640x480 to 256x128", [] { return randomImage(640, 480, 1, 13); }, 256, 128,
        "nearest"));
    out.push_back(resizeCase(
        "nearest 333x222 to 100x70", [] { return randomImage(333, 222, 1, 14); }, 100, 70,
        "nearest"));
    out.push_back(resizeCase(
        "nearest up 50x40 to 333x177", [] { return randomImage(50, 40, 3, 15); }, 333, 177,
        "nearest"));

    auto gaussian = [&](QString name, std::function<cv::Mat()> input, double radius) {
        out.push_back({std::move(name), std::move(input),
                       QJsonObject{{"op", "gaussian"}, {"radius", radius}},
                       [=](const cv::Mat& m) { return pillowGaussianBlur(m, float(radius)); }});
    };
    // EPIC-ROI: radius 25 // 5 = 5 after the resize; 25 at full resolution for Mask R-CNN + X.
    gaussian(
        "gaussian 5 random 384x216", [] { return randomImage(384, 216, 1, 16); }, 5);
    gaussian(
        "gaussian 5 edges 384x216", [] { return edgeImage(384, 216); }, 5);
    gaussian(
        "gaussian 25 smooth 1920x1080", [] { return smoothImage(1920, 1080, 1); }, 25);
    gaussian(
        "gaussian 25 random 1920x1080", [] { return randomImage(1920, 1080, 1, 17); }, 25);
    gaussian(
        "gaussian 2.5 rgb 200x100", [] { return randomImage(200, 100, 3, 18); }, 2.5);
    gaussian(
        "gaussian 0 is identity", [] { return randomImage(64, 48, 1, 19); }, 0);
    gaussian(
        "gaussian 25 on 10x7 (radius beyond the image)", [] { return randomImage(10, 7, 1, 20); },
        25);
    auto box = [&](QString name, std::function<cv::Mat()> input, double radius) {
        out.push_back({std::move(name), std::move(input),
                       QJsonObject{{"op", "boxblur"}, {"radius", radius}},
                       [=](const cv::Mat& m) { return pillowBoxBlur(m, float(radius)); }});
    };
    box(
        "box blur 1.7 random 300x200", [] { return randomImage(300, 200, 1, 21); }, 1.7);
    box(
        "box blur 3 rgb 120x90", [] { return randomImage(120, 90, 3, 22); }, 3);
    auto crop = [&](QString name, double l, double t, double r, double b) {
        out.push_back({std::move(name), [] { return randomImage(456, 256, 3, 23); },
                       QJsonObject{{"op", "crop"}, {"box", QJsonArray{l, t, r, b}}},
                       [=](const cv::Mat& m) { return pillowCrop(m, l, t, r, b); }});
    };
    crop("crop halves round to even", 10.5, 20.5, 100.5, 81.5);
    crop("crop outside is black", -20.2, -5.7, 50.1, 30.9);
    crop("crop past the bottom right", 400.49, 200.51, 500, 300);
    return out;
}

void writeRaw(const fs::path& file, const cv::Mat& m)
{
    std::ofstream out(file, std::ios::binary);
    for (int y = 0; y < m.rows; ++y)
        out.write(m.ptr<char>(y), std::streamsize(m.cols * m.elemSize()));
}

cv::Mat readRaw(const fs::path& file, int rows, int cols, int type)
{
    cv::Mat m(rows, cols, type);
    std::ifstream in(file, std::ios::binary);
    in.read(m.ptr<char>(), std::streamsize(m.total() * m.elemSize()));
    if (in.gcount() != std::streamsize(m.total() * m.elemSize()))
        return {};
    return m;
}

QJsonArray shapeOf(const cv::Mat& m)
{
    QJsonArray shape{m.rows, m.cols};
    if (m.channels() > 1)
        shape.append(m.channels());
    return shape;
}

/// Where the first difference is, for a readable failure.
QString firstDifference(const cv::Mat& a, const cv::Mat& b)
{
    if (a.size() != b.size() || a.type() != b.type())
        return QStringLiteral("size/type %1x%2 vs %3x%4")
            .arg(a.cols)
            .arg(a.rows)
            .arg(b.cols)
            .arg(b.rows);
    for (int y = 0; y < a.rows; ++y)
        for (int x = 0; x < a.cols * a.channels(); ++x)
            if (a.ptr<unsigned char>(y)[x] != b.ptr<unsigned char>(y)[x])
                return QStringLiteral("first difference at row %1 value %2: ours %3, Pillow %4")
                    .arg(y)
                    .arg(x)
                    .arg(a.ptr<unsigned char>(y)[x])
                    .arg(b.ptr<unsigned char>(y)[x]);
    return {};
}

std::uint32_t crc32(const unsigned char* data, std::size_t n)
{
    std::uint32_t c = 0xffffffffu;
    for (std::size_t i = 0; i < n; ++i) {
        c ^= data[i];
        for (int k = 0; k < 8; ++k)
            c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return ~c;
}

/// Sets IHDR byte `offset` (0-based within the chunk data) and fixes the chunk's CRC.
std::vector<unsigned char> patchHeader(std::vector<unsigned char> png, int offset, unsigned char v)
{
    png[16 + offset] = v;
    const std::uint32_t c = crc32(png.data() + 12, 17);
    for (int i = 0; i < 4; ++i)
        png[29 + i] = static_cast<unsigned char>(c >> (24 - 8 * i));
    return png;
}

} // namespace

class TestPillowImaging : public QObject {
    Q_OBJECT

    QTemporaryDir m_dir;
    QString m_skip;
    std::vector<Case> m_cases;
    std::map<QString, cv::Mat> m_inputs;

    fs::path file(const QString& name) const
    {
        return fs::path(m_dir.path().toStdString()) / name.toStdString();
    }

    /// Runs pillow_reference.py on `jobs`; sets m_skip when Python or Pillow is missing.
    bool runPython(const QJsonArray& jobs)
    {
        const QString jobFile = QString::fromStdString(file("jobs.json").string());
        QFile f(jobFile);
        if (!f.open(QIODevice::WriteOnly))
            return false;
        f.write(QJsonDocument(jobs).toJson());
        f.close();
        QProcess p;
        p.start(QString::fromLatin1(kPython),
                {QStringLiteral(HP_SOURCE_DIR "/tests/core/imaging/pillow_reference.py"), jobFile});
        if (!p.waitForFinished(120000) || p.exitCode() == 3) {
            m_skip = QStringLiteral("Pillow not available: %1")
                         .arg(QString::fromUtf8(p.readAllStandardError()));
            return false;
        }
        if (p.exitCode() != 0)
            qWarning("%s", p.readAllStandardError().constData());
        return p.exitCode() == 0;
    }

private Q_SLOTS:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        if (!QFileInfo::exists(QString::fromLatin1(kPython))) {
            m_skip = QStringLiteral("%1 not found").arg(QString::fromLatin1(kPython));
            return;
        }
        m_cases = cases();
        QJsonArray jobs;
        for (std::size_t i = 0; i < m_cases.size(); ++i) {
            const cv::Mat input = m_cases[i].input();
            m_inputs[m_cases[i].name] = input;
            QJsonObject job = m_cases[i].op;
            job[QStringLiteral("input")] =
                QString::fromStdString(file(QString("in%1").arg(i)).string());
            job[QStringLiteral("output")] =
                QString::fromStdString(file(QString("out%1").arg(i)).string());
            job[QStringLiteral("shape")] = shapeOf(input);
            writeRaw(file(QString("in%1").arg(i)), input);
            jobs.append(job);
        }
        // PNGs written by Pillow with different encoders settings, decoded by Pillow.
        const std::vector<std::pair<const char*, cv::Mat>> pngs = {
            {"L", randomImage(333, 97, 1, 30)},  {"L", edgeImage(1920, 1080)},
            {"RGB", randomImage(64, 80, 3, 31)}, {"RGBA", randomImage(50, 21, 4, 32)},
            {"LA", randomImage(17, 33, 2, 33)},
        };
        int k = 0;
        for (const auto& [mode, image] : pngs) {
            for (const QJsonObject& options : {QJsonObject{}, QJsonObject{{"compress_level", 0}},
                                               QJsonObject{{"optimize", true}}}) {
                const QString png = QStringLiteral("pil%1.png").arg(k);
                writeRaw(file(QStringLiteral("pilraw%1").arg(k)), image);
                jobs.append(QJsonObject{
                    {"op", "encode-png"},
                    {"mode", mode},
                    {"options", options},
                    {"input",
                     QString::fromStdString(file(QStringLiteral("pilraw%1").arg(k)).string())},
                    {"shape", shapeOf(image)},
                    {"output", QString::fromStdString(file(png).string())}});
                m_pngs.push_back({png, image});
                ++k;
            }
        }
        QVERIFY(runPython(jobs) || !m_skip.isEmpty());
    }

    void matchesPillow_data()
    {
        QTest::addColumn<int>("index");
        for (std::size_t i = 0; i < cases().size(); ++i)
            QTest::newRow(qPrintable(cases()[i].name)) << int(i);
    }
    void matchesPillow()
    {
        if (!m_skip.isEmpty())
            QSKIP(qPrintable(m_skip));
        QFETCH(int, index);
        const Case& c = m_cases[std::size_t(index)];
        const cv::Mat& input = m_inputs[c.name];
        const cv::Mat ours = c.ours(input);
        const cv::Mat pillow =
            readRaw(file(QString("out%1").arg(index)), ours.rows, ours.cols, ours.type());
        QVERIFY2(!pillow.empty(), "Pillow's output has another size than ours");
        const QString diff = firstDifference(ours, pillow);
        QVERIFY2(diff.isEmpty(), qPrintable(diff));
    }

    void decodesPillowPngs()
    {
        if (!m_skip.isEmpty())
            QSKIP(qPrintable(m_skip));
        for (const auto& [name, expected] : m_pngs) {
            const cv::Mat decoded = readPng(file(name));
            const QString diff = firstDifference(decoded, expected);
            QVERIFY2(diff.isEmpty(), qPrintable(name + ": " + diff));
        }
    }

    void decodesEpicRoiMasksLikeLibpng()
    {
        // The real masks (long runs, every PNG filter type) against libpng via OpenCV.
        HP_REQUIRE_SHARED_DATA("epic-roi/roi-data");
        const fs::path root = hp::test::sharedDataDir() / "epic-roi" / "roi-data";
        int checked = 0;
        for (const char* folder : {"GT0_cat1234", "GT20_cat2", "GT20_cat4"}) {
            int n = 0;
            for (const auto& entry : fs::directory_iterator(root / folder)) {
                if (n++ == 4)
                    break;
                const cv::Mat libpng = cv::imread(entry.path().string(), cv::IMREAD_UNCHANGED);
                const QString diff = firstDifference(readPng(entry.path()), libpng);
                QVERIFY2(diff.isEmpty(),
                         qPrintable(QString::fromStdString(entry.path().string()) + ": " + diff));
                ++checked;
            }
        }
        QCOMPARE(checked, 12);
    }

    void decodesOpenCvPngs_data()
    {
        QTest::addColumn<int>("channels");
        QTest::addColumn<int>("compression");
        QTest::newRow("grey, level 1") << 1 << 1;
        QTest::newRow("grey, level 9") << 1 << 9;
        QTest::newRow("colour, level 3") << 3 << 3;
    }
    void decodesOpenCvPngs()
    {
        QFETCH(int, channels);
        QFETCH(int, compression);
        const cv::Mat image = channels == 1 ? smoothImage(321, 123, 1) : randomImage(99, 77, 3, 40);
        std::vector<unsigned char> png;
        QVERIFY(cv::imencode(".png", image, png, {cv::IMWRITE_PNG_COMPRESSION, compression}));
        const cv::Mat decoded = decodePng(std::as_bytes(std::span(png)), "mem.png");
        // OpenCV writes BGR; the decoder keeps file order (RGB), so compare with the file's view.
        cv::Mat expected = image;
        if (channels == 3)
            cv::cvtColor(image, expected, cv::COLOR_BGR2RGB);
        QVERIFY2(firstDifference(decoded, expected).isEmpty(),
                 qPrintable(firstDifference(decoded, expected)));
    }

    void badPngsGiveClearErrors_data()
    {
        QTest::addColumn<int>("damage");
        QTest::addColumn<QString>("message");
        QTest::newRow("empty file") << 0 << "not a PNG file";
        QTest::newRow("cut in the image data") << 1 << "truncated";
        QTest::newRow("cut before IEND") << 2 << "before IEND";
        QTest::newRow("flipped bit in IDAT") << 3 << "CRC error in chunk IDAT";
        QTest::newRow("16-bit samples") << 4 << "bit depth 16 is not supported";
        QTest::newRow("interlaced") << 5 << "interlaced";
        QTest::newRow("absurd size") << 6 << "over the limit";
        QTest::newRow("JPEG bytes") << 7 << "not a PNG file";
    }
    void badPngsGiveClearErrors()
    {
        QFETCH(int, damage);
        QFETCH(QString, message);
        std::vector<unsigned char> png;
        QVERIFY(cv::imencode(".png", smoothImage(200, 100, 1), png));
        switch (damage) {
        case 0:
            png.clear();
            break;
        case 1:
            png.resize(png.size() / 2);
            break;
        case 2:
            png.resize(png.size() - 12);
            break;
        case 3:
            png[png.size() / 2] ^= 0x10;
            break;
        case 4:
            png = patchHeader(png, 8, 16);
            break;
        case 5:
            png = patchHeader(png, 12, 1);
            break;
        case 6:
            png = patchHeader(png, 0, 0x40);
            break; // width 1 Gi pixels
        case 7:
            QVERIFY(cv::imencode(".jpg", smoothImage(20, 10, 1), png));
            break;
        }
        const fs::path path = file(QStringLiteral("bad%1.png").arg(damage));
        std::ofstream(path, std::ios::binary)
            .write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
        try {
            readPng(path);
            QFAIL("decoded a damaged PNG");
        } catch (const FileError& e) {
            const QString what = QString::fromUtf8(e.what());
            QVERIFY2(what.startsWith(QString::fromStdString(path.string()) + ": "),
                     qPrintable(what));
            QVERIFY2(what.contains(message), qPrintable(what));
        }
    }

    void nearestIndicesFollowTheSpec()
    {
        // reference.md §6.3: 1920 -> 384 takes pixel 5x + 2; §7.2: Pillow floor((x+0.5)·2.5)
        // and floor((y+0.5)·3.75), torch floor(x·2.5) and floor(y·3.75).
        const auto roi = pillowNearestIndices(1920, 384);
        for (int x = 0; x < 384; ++x)
            QCOMPARE(roi[std::size_t(x)], 5 * x + 2);
        const auto pw = pillowNearestIndices(640, 256);
        const auto ph = pillowNearestIndices(480, 128);
        const auto tw = torchNearestIndices(640, 256);
        const auto th = torchNearestIndices(480, 128);
        for (int x = 0; x < 256; ++x) {
            QCOMPARE(pw[std::size_t(x)], int(std::floor((x + 0.5) * 2.5)));
            QCOMPARE(tw[std::size_t(x)], int(std::floor(x * 2.5)));
        }
        for (int y = 0; y < 128; ++y) {
            QCOMPARE(ph[std::size_t(y)], int(std::floor((y + 0.5) * 3.75)));
            QCOMPARE(th[std::size_t(y)], int(std::floor(y * 3.75)));
        }
    }

    void gaussianBoxRadius()
    {
        QVERIFY(std::abs(pillowGaussianBoxRadius(5, 3) - 4.45f) < 1e-5f);
        QVERIFY(std::abs(pillowGaussianBoxRadius(25, 3) - 24.49f) < 1e-4f);
        QCOMPARE(pillowGaussianBoxRadius(0, 3), 0.0f);
    }

    void resizerEqualsPillowResize_data()
    {
        QTest::addColumn<int>("channels");
        QTest::addColumn<int>("cachedAxes");
        QTest::newRow("rgb, kernels kept") << 3 << 64;
        QTest::newRow("rgb, 3 axes kept (evictions)") << 3 << 3;
        QTest::newRow("grey, 3 axes kept (evictions)") << 1 << 3;
    }
    void resizerEqualsPillowResize()
    {
        // One resizer over many crops of random boxes of a frame, a few sizes repeating, each
        // written into a slot of a strip: every slot equals pillowResize of the same crop, and
        // nothing outside the slot is written.
        QFETCH(int, channels);
        QFETCH(int, cachedAxes);
        const cv::Mat frame = randomImage(456, 256, channels, 50 + channels);
        PillowResizer resizer{std::size_t(cachedAxes)};
        cv::RNG rng(cachedAxes * 7 + channels);
        const PillowFilter filters[] = {PillowFilter::Lanczos, PillowFilter::Bicubic,
                                        PillowFilter::Bilinear, PillowFilter::Nearest};
        cv::Mat strip(128, 128 * 4, frame.type());
        for (int i = 0; i < 120; ++i) {
            // Half the crops reuse one of four sizes, the others are new.
            const int w = i % 2 ? 20 + 37 * (i % 4) : rng.uniform(1, 300);
            const int h = i % 2 ? 15 + 29 * (i % 4) : rng.uniform(1, 220);
            const cv::Rect box(rng.uniform(0, 456 - std::min(w, 455)),
                               rng.uniform(0, 256 - std::min(h, 255)), std::min(w, 456),
                               std::min(h, 256));
            cv::Rect inside = box & cv::Rect(0, 0, 456, 256);
            if (i % 7 == 0) // a same-size "resize" (a copy)
                inside &= cv::Rect(inside.tl(), cv::Size(128, 128));
            const cv::Size size = i % 7 == 0 ? inside.size() : cv::Size(128, 128 - i % 3);
            const PillowFilter filter = filters[i % 4];
            strip.setTo(cv::Scalar::all(77));
            cv::Mat slot = strip(cv::Rect(cv::Point(128 * (i % 4), 0), size));
            resizer.resize(frame(inside), slot, filter);
            const QString diff =
                firstDifference(slot, pillowResize(frame(inside).clone(), size, filter));
            QVERIFY2(diff.isEmpty(), qPrintable(QStringLiteral("crop %1 (%2x%3 to %4x%5): %6")
                                                    .arg(i)
                                                    .arg(inside.width)
                                                    .arg(inside.height)
                                                    .arg(size.width)
                                                    .arg(size.height)
                                                    .arg(diff)));
            slot.setTo(cv::Scalar::all(77));
            QCOMPARE(cv::countNonZero(strip.reshape(1) != 77), 0);
        }
        cv::Mat otherType(8, 8, channels == 1 ? CV_8UC3 : CV_8UC1);
        QVERIFY_THROWS_EXCEPTION(InvalidArgument,
                                 resizer.resize(frame, otherType, PillowFilter::Box));
    }

    void refusesUnsupportedInput()
    {
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, pillowResize(cv::Mat(10, 10, CV_16UC1), {5, 5},
                                                               PillowFilter::Lanczos));
        QVERIFY_THROWS_EXCEPTION(
            InvalidArgument, pillowResize(cv::Mat(10, 10, CV_8UC1), {0, 5}, PillowFilter::Lanczos));
        QVERIFY_THROWS_EXCEPTION(InvalidArgument, pillowGaussianBlur(cv::Mat(10, 10, CV_8UC1), -1));
        QVERIFY_THROWS_EXCEPTION(InvalidArgument,
                                 pillowGaussianBlur(cv::Mat(10, 10, CV_8UC1), std::nanf("")));
    }

private:
    std::vector<std::pair<QString, cv::Mat>> m_pngs;
};

QTEST_GUILESS_MAIN(TestPillowImaging)
#include "tst_pillowimaging.moc"
