// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/io/hoa.h"

#include "core/base/error.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/io/pickle.h"
#include "core/io/protowire.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace hp::core {
namespace {

double readFloat(ProtoReader& r, WireType type, std::string_view name, std::uint32_t field)
{
    r.expect(type, WireType::Fixed32, name, field);
    return double(std::bit_cast<float>(r.fixed32()));
}

std::int64_t readEnum(ProtoReader& r, WireType type, std::string_view name, std::uint32_t field,
                      std::int64_t max)
{
    r.expect(type, WireType::Varint, name, field);
    const std::int64_t value = std::int32_t(std::uint32_t(r.varint())); // int32 on the wire
    if (value < 0 || value > max)
        throw Error(str(name, " ", value, " is not a known value (0..", max, ") (at byte ",
                        r.offset(), ")"));
    return value;
}

void decodeBox(ProtoReader r, Box& box)
{
    std::uint32_t field;
    WireType type;
    while (r.next(field, type)) {
        switch (field) {
        case 1:
            box.left = readFloat(r, type, "bbox.left", field);
            break;
        case 2:
            box.top = readFloat(r, type, "bbox.top", field);
            break;
        case 3:
            box.right = readFloat(r, type, "bbox.right", field);
            break;
        case 4:
            box.bottom = readFloat(r, type, "bbox.bottom", field);
            break;
        default:
            r.skip(type);
        }
    }
}

void decodeVector(ProtoReader r, Vec2& v)
{
    std::uint32_t field;
    WireType type;
    while (r.next(field, type)) {
        if (field == 1)
            v.x = readFloat(r, type, "object_offset.x", field);
        else if (field == 2)
            v.y = readFloat(r, type, "object_offset.y", field);
        else
            r.skip(type);
    }
}

std::span<const std::byte> readMessage(ProtoReader& r, WireType type, std::string_view name,
                                       std::uint32_t field)
{
    r.expect(type, WireType::LengthDelimited, name, field);
    return r.bytes();
}

HandDetection decodeHand(ProtoReader r)
{
    HandDetection hand;
    std::uint32_t field;
    WireType type;
    while (r.next(field, type)) {
        switch (field) {
        case 1:
            decodeBox(r.nested(readMessage(r, type, "hand.bbox", field)), hand.box);
            break;
        case 2:
            hand.score = float(readFloat(r, type, "hand.score", field));
            break;
        case 3:
            hand.state = HandState(readEnum(r, type, "hand.state", field, 4));
            break;
        case 4:
            decodeVector(r.nested(readMessage(r, type, "hand.object_offset", field)),
                         hand.objectOffset);
            break;
        case 5:
            hand.side = HandSide(readEnum(r, type, "hand.side", field, 1));
            break;
        default:
            r.skip(type);
        }
    }
    return hand;
}

ObjectDetection decodeObject(ProtoReader r)
{
    ObjectDetection object;
    std::uint32_t field;
    WireType type;
    while (r.next(field, type)) {
        if (field == 1)
            decodeBox(r.nested(readMessage(r, type, "object.bbox", field)), object.box);
        else if (field == 2)
            object.score = float(readFloat(r, type, "object.score", field));
        else
            r.skip(type);
    }
    return object;
}

/// Writes a float field unless it is +0.0 (proto3 omits a field whose bits are all zero).
void putFloat(ProtoWriter& w, std::uint32_t field, double value)
{
    const std::uint32_t bits = std::bit_cast<std::uint32_t>(float(value));
    if (bits == 0)
        return;
    w.key(field, WireType::Fixed32);
    w.fixed32(bits);
}

void putEnum(ProtoWriter& w, std::uint32_t field, std::int64_t value)
{
    if (value == 0)
        return;
    w.key(field, WireType::Varint);
    w.varint(std::uint64_t(value));
}

std::string encodeBox(const Box& box)
{
    ProtoWriter w;
    putFloat(w, 1, box.left);
    putFloat(w, 2, box.top);
    putFloat(w, 3, box.right);
    putFloat(w, 4, box.bottom);
    return std::move(w.out());
}

} // namespace

FrameDetections decodeDetections(std::span<const std::byte> bytes)
{
    FrameDetections frame;
    ProtoReader r(bytes);
    std::uint32_t field;
    WireType type;
    while (r.next(field, type)) {
        switch (field) {
        case 1: {
            const auto text = readMessage(r, type, "video_id", field);
            frame.videoId.assign(reinterpret_cast<const char*>(text.data()), text.size());
            break;
        }
        case 2:
            r.expect(type, WireType::Varint, "frame_number", field);
            frame.frameNumber = std::int32_t(std::uint32_t(r.varint()));
            break;
        case 3: {
            const auto payload = readMessage(r, type, "hands", field);
            try {
                frame.hands.push_back(decodeHand(r.nested(payload)));
            } catch (const Error& e) {
                throw Error(str("hand ", frame.hands.size(), ": ", e.what()));
            }
            break;
        }
        case 4: {
            const auto payload = readMessage(r, type, "objects", field);
            try {
                frame.objects.push_back(decodeObject(r.nested(payload)));
            } catch (const Error& e) {
                throw Error(str("object ", frame.objects.size(), ": ", e.what()));
            }
            break;
        }
        default:
            r.skip(type);
        }
    }
    return frame;
}

std::string encodeDetections(const FrameDetections& frame)
{
    ProtoWriter w;
    if (!frame.videoId.empty())
        w.bytes(1, frame.videoId);
    if (frame.frameNumber != 0) {
        w.key(2, WireType::Varint);
        w.varint(std::uint64_t(std::int64_t(frame.frameNumber))); // negative: 10 bytes
    }
    for (const HandDetection& hand : frame.hands) {
        ProtoWriter h;
        h.bytes(1, encodeBox(hand.box));
        putFloat(h, 2, hand.score);
        putEnum(h, 3, std::int64_t(hand.state));
        ProtoWriter offset;
        putFloat(offset, 1, hand.objectOffset.x);
        putFloat(offset, 2, hand.objectOffset.y);
        h.bytes(4, offset.out());
        putEnum(h, 5, std::int64_t(hand.side));
        w.bytes(3, h.out());
    }
    for (const ObjectDetection& object : frame.objects) {
        ProtoWriter o;
        o.bytes(1, encodeBox(object.box));
        putFloat(o, 2, object.score);
        w.bytes(4, o.out());
    }
    return std::move(w.out());
}

std::vector<std::string> readHoaPickleRaw(const std::filesystem::path& path)
{
    const PyValue value = readPickleFile(path);
    if (value.kind() != PyValue::Kind::List)
        throw FileError(path, str("not an HOA detection pickle: expected a list of bytes, got ",
                                  value.kindName()));
    std::vector<std::string> frames;
    frames.reserve(value.items().size());
    for (const PyValue& item : value.items()) {
        if (item.kind() != PyValue::Kind::Bytes)
            throw FileError(path, str("entry ", frames.size(), " is ", item.kindName(),
                                      ", expected bytes (a serialized Detections message)"));
        frames.push_back(item.asBytes());
    }
    return frames;
}

std::vector<FrameDetections> readHoaPickle(const std::filesystem::path& path)
{
    const std::vector<std::string> raw = readHoaPickleRaw(path);
    std::vector<FrameDetections> frames;
    frames.reserve(raw.size());
    for (const std::string& bytes : raw) {
        try {
            frames.push_back(decodeDetections(std::as_bytes(std::span(bytes))));
        } catch (const Error& e) {
            throw FileError(
                path, str("frame ", frames.size() + 1, " (index ", frames.size(), "): ", e.what()));
        }
    }
    return frames;
}

void writeHoaPickle(const std::filesystem::path& path, const std::vector<FrameDetections>& frames)
{
    PyValue::Items items;
    items.reserve(frames.size());
    for (const FrameDetections& frame : frames)
        items.push_back(PyValue::bytes(encodeDetections(frame)));
    writeFileAtomic(path, writePickle(PyValue::list(std::move(items))));
}

std::string DetectionCheck::summary() const
{
    if (ok())
        return {};
    std::vector<std::string> parts;
    if (nonFinite)
        parts.push_back(str(nonFinite, " NaN/inf"));
    if (negative)
        parts.push_back(str(negative, " negative"));
    if (beyondOne)
        parts.push_back(str(beyondOne, " above 1"));
    if (inverted)
        parts.push_back(str(inverted, " inverted"));
    return str(total(), " bad box", total() == 1 ? "" : "es", " (", join(parts, ", "),
               "); first at frame index ", firstBadFrame, ": ", firstProblem);
}

void checkDetections(const FrameDetections& frame, std::int64_t frameIndex, DetectionCheck& check)
{
    auto visit = [&](const Box& box, double score, const Vec2* offset, const std::string& what) {
        const double values[] = {box.left, box.top, box.right, box.bottom};
        const char* problem = nullptr;
        auto finite = [](double v) { return std::isfinite(v); };
        if (!std::all_of(std::begin(values), std::end(values), finite) || !std::isfinite(score) ||
            (offset && !(std::isfinite(offset->x) && std::isfinite(offset->y)))) {
            ++check.nonFinite;
            problem = "NaN/inf value in";
        } else if (std::any_of(std::begin(values), std::end(values),
                               [](double v) { return v < 0; })) {
            ++check.negative;
            problem = "negative";
        } else if (std::any_of(std::begin(values), std::end(values),
                               [](double v) { return v > 1; })) {
            ++check.beyondOne;
            problem = "above-1";
        } else if (box.left > box.right || box.top > box.bottom) {
            ++check.inverted;
            problem = "inverted";
        }
        if (problem && check.firstBadFrame < 0) {
            check.firstBadFrame = frameIndex;
            check.firstProblem = str(what, ": ", problem, " box (", box.left, ", ", box.top, ", ",
                                     box.right, ", ", box.bottom, ")");
        }
    };
    for (std::size_t k = 0; k < frame.hands.size(); ++k)
        visit(frame.hands[k].box, frame.hands[k].score, &frame.hands[k].objectOffset,
              str("hand ", k));
    for (std::size_t k = 0; k < frame.objects.size(); ++k)
        visit(frame.objects[k].box, frame.objects[k].score, nullptr, str("object ", k));
}

} // namespace hp::core
