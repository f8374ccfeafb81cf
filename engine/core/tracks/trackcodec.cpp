// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tracks/trackcodec.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <bit>
#include <cstdint>
#include <cstring>

namespace hp::core {
namespace {

constexpr std::uint32_t kVersion = 1;

class Writer {
public:
    Writer(const char (&tag)[5], std::size_t count)
    {
        m_out.append(tag, 4);
        u32(kVersion);
        u32(std::uint32_t(count));
    }
    void u32(std::uint32_t v)
    {
        for (int k = 0; k < 4; ++k)
            m_out.push_back(char((v >> (8 * k)) & 0xff));
    }
    void i32(std::int32_t v) { u32(std::uint32_t(v)); }
    void u8(std::uint8_t v) { m_out.push_back(char(v)); }
    void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
    void f64(double v)
    {
        const auto bits = std::bit_cast<std::uint64_t>(v);
        u32(std::uint32_t(bits));
        u32(std::uint32_t(bits >> 32));
    }
    void box(const Box& b)
    {
        f64(b.left);
        f64(b.top);
        f64(b.right);
        f64(b.bottom);
    }
    std::string take() { return std::move(m_out); }

private:
    std::string m_out;
};

class Reader {
public:
    /// Checks the tag and version and that `count` records of `recordSize` bytes (plus
    /// `trailer` bytes) are exactly what is left.
    Reader(std::span<const std::byte> blob, const char (&tag)[5], const char* what,
           std::size_t recordSize, std::size_t trailer = 0)
        : m_blob(blob)
        , m_what(what)
    {
        if (blob.size() < 12 || std::memcmp(blob.data(), tag, 4) != 0)
            fail(str("not a ", tag, " blob (", blob.size(), " bytes)"));
        m_at = 4;
        const std::uint32_t version = u32();
        if (version != kVersion)
            fail(str("version ", version, " is not supported (this build reads ", kVersion, ")"));
        m_count = u32();
        const std::size_t left = blob.size() - m_at;
        if (recordSize != 0 && (left < trailer || (left - trailer) / recordSize < m_count ||
                                left != trailer + std::size_t(m_count) * recordSize))
            fail(str(left, " bytes left for ", m_count, " records of ", recordSize,
                     trailer ? str(" and ", trailer, " more") : std::string()));
    }
    std::size_t count() const noexcept { return m_count; }
    std::uint32_t u32()
    {
        need(4);
        std::uint32_t v = 0;
        for (int k = 0; k < 4; ++k)
            v |= std::uint32_t(std::to_integer<std::uint8_t>(m_blob[m_at + k])) << (8 * k);
        m_at += 4;
        return v;
    }
    std::int32_t i32() { return std::int32_t(u32()); }
    std::uint8_t u8()
    {
        need(1);
        return std::to_integer<std::uint8_t>(m_blob[m_at++]);
    }
    float f32() { return std::bit_cast<float>(u32()); }
    double f64()
    {
        const std::uint64_t lo = u32();
        const std::uint64_t hi = u32();
        return std::bit_cast<double>(lo | (hi << 32));
    }
    Box box()
    {
        Box b;
        b.left = f64();
        b.top = f64();
        b.right = f64();
        b.bottom = f64();
        return b;
    }
    std::size_t left() const noexcept { return m_blob.size() - m_at; }
    void finish() const
    {
        if (m_at != m_blob.size())
            fail(str(m_blob.size() - m_at, " bytes after the last record"));
    }
    [[noreturn]] void fail(const std::string& reason) const
    {
        throw Error(str(m_what, ": ", reason));
    }

private:
    void need(std::size_t n) const
    {
        if (m_blob.size() - m_at < n)
            fail(str("truncated at byte ", m_at));
    }

    std::span<const std::byte> m_blob;
    const char* m_what;
    std::size_t m_at = 0;
    std::uint32_t m_count = 0;
};

constexpr std::size_t kBoxBytes = 32;
constexpr std::size_t kEntryBytes = 8;
constexpr std::size_t kObjectBytes = kBoxBytes + 4;
// entry, frame, object index, object, crop, hand index, hand box, score, state, side, offset,
// hand crop presence and box.
constexpr std::size_t kSampleBytes =
    12 + kObjectBytes + kBoxBytes + 4 + kBoxBytes + 4 + 2 + 16 + 1 + kBoxBytes;
constexpr std::size_t kHandFrameBytes = kBoxBytes + 8 + 8;

HandState checkedState(std::uint8_t v, const Reader& r)
{
    if (v > std::uint8_t(HandState::StationaryObject))
        r.fail(str("hand state ", int(v), " is not a HandState"));
    return HandState(v);
}

HandSide checkedSide(std::uint8_t v, const Reader& r)
{
    if (v > 1)
        r.fail(str("hand side ", int(v), " is not a HandSide"));
    return HandSide(v);
}

} // namespace

std::string encodeTrackEntries(const ObjectTrack& track)
{
    Writer w("HPTE", track.entries.size());
    for (const TrackEntry& e : track.entries) {
        w.i32(e.frame);
        w.i32(e.object);
    }
    w.box(track.last.box);
    w.f32(track.last.score);
    return w.take();
}

void decodeTrackEntries(std::span<const std::byte> blob, ObjectTrack& track)
{
    Reader r(blob, "HPTE", "track entries", kEntryBytes, kObjectBytes);
    track.entries.resize(r.count());
    for (TrackEntry& e : track.entries) {
        e.frame = r.i32();
        e.object = r.i32();
    }
    track.last.box = r.box();
    track.last.score = r.f32();
    r.finish();
}

std::string encodeTrackSamples(std::span<const ObjectTrackSample> samples)
{
    Writer w("HPTS", samples.size());
    for (const ObjectTrackSample& s : samples) {
        w.i32(s.entry);
        w.i32(s.frame);
        w.i32(s.objectIndex);
        w.box(s.object.box);
        w.f32(s.object.score);
        w.box(s.objectCrop);
        w.i32(s.hand ? s.handIndex : -1);
        const HandDetection hand = s.hand.value_or(HandDetection{});
        w.box(hand.box);
        w.f32(hand.score);
        w.u8(std::uint8_t(hand.state));
        w.u8(std::uint8_t(hand.side));
        w.f64(hand.objectOffset.x);
        w.f64(hand.objectOffset.y);
        w.u8(s.handCrop ? 1 : 0);
        w.box(s.handCrop.value_or(Box{}));
    }
    return w.take();
}

std::vector<ObjectTrackSample> decodeTrackSamples(std::span<const std::byte> blob)
{
    Reader r(blob, "HPTS", "track samples", kSampleBytes);
    std::vector<ObjectTrackSample> samples(r.count());
    for (ObjectTrackSample& s : samples) {
        s.entry = r.i32();
        s.frame = r.i32();
        s.objectIndex = r.i32();
        s.object.box = r.box();
        s.object.score = r.f32();
        s.objectCrop = r.box();
        s.handIndex = r.i32();
        HandDetection hand;
        hand.box = r.box();
        hand.score = r.f32();
        hand.state = checkedState(r.u8(), r);
        hand.side = checkedSide(r.u8(), r);
        hand.objectOffset.x = r.f64();
        hand.objectOffset.y = r.f64();
        if (s.handIndex >= 0)
            s.hand = hand;
        else if (s.handIndex != -1)
            r.fail(str("hand index ", s.handIndex, " is negative"));
        const std::uint8_t hasCrop = r.u8();
        const Box crop = r.box();
        if (hasCrop > 1 || (hasCrop == 1) != s.hand.has_value())
            r.fail("a hand crop without a hand (or the reverse)");
        if (hasCrop)
            s.handCrop = crop;
    }
    r.finish();
    return samples;
}

std::string encodeHandTrackFrames(const HandTrack& track)
{
    Writer w("HPHF", track.boxes.size());
    for (std::size_t i = 0; i < track.boxes.size(); ++i) {
        w.box(track.boxes[i]);
        w.f64(track.scores[i]);
        w.i32(track.hands[i]);
        w.i32(track.objects[i]);
    }
    return w.take();
}

void decodeHandTrackFrames(std::span<const std::byte> blob, HandTrack& track)
{
    Reader r(blob, "HPHF", "hand track frames", kHandFrameBytes);
    if (std::int64_t(r.count()) != std::int64_t(track.end) - track.start)
        r.fail(str(r.count(), " frames for the run [", track.start, ", ", track.end, ")"));
    track.boxes.resize(r.count());
    track.scores.resize(r.count());
    track.hands.resize(r.count());
    track.objects.resize(r.count());
    for (std::size_t i = 0; i < r.count(); ++i) {
        track.boxes[i] = r.box();
        track.scores[i] = r.f64();
        track.hands[i] = r.i32();
        track.objects[i] = r.i32();
    }
    r.finish();
}

std::string encodeAcpFrame(const AcpFrame& frame)
{
    Writer w("HPAF", frame.objects.size());
    w.u8((frame.leftHand ? 1 : 0) | (frame.rightHand ? 2 : 0));
    w.box(frame.leftHand.value_or(Box{}));
    w.box(frame.rightHand.value_or(Box{}));
    for (std::size_t k = 0; k < frame.objects.size(); ++k) {
        w.box(frame.objects[k]);
        w.f32(frame.objectScores[k]);
    }
    return w.take();
}

AcpFrame decodeAcpFrame(std::span<const std::byte> blob, int frameIndex)
{
    Reader r(blob, "HPAF", "ACP frame", kObjectBytes, 1 + 2 * kBoxBytes);
    AcpFrame f;
    f.frame = frameIndex;
    const std::uint8_t hands = r.u8();
    if (hands > 3)
        r.fail(str("hand flags ", int(hands), " are not 0..3"));
    const Box left = r.box();
    const Box right = r.box();
    if (hands & 1)
        f.leftHand = left;
    if (hands & 2)
        f.rightHand = right;
    f.objects.resize(r.count());
    f.objectScores.resize(r.count());
    for (std::size_t k = 0; k < r.count(); ++k) {
        f.objects[k] = r.box();
        f.objectScores[k] = r.f32();
    }
    r.finish();
    return f;
}

} // namespace hp::core
