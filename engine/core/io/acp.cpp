// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/io/acp.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "core/io/pickle.h"

#include <charconv>

namespace hp::core {
namespace {

Box toBox(const PyValue& value, const char* what)
{
    const auto& items = value.items();
    if (items.size() != 4)
        throw Error(str(what, ": expected 4 numbers (l, t, r, b), got ", items.size()));
    try {
        return {items[0].asNumber(), items[1].asNumber(), items[2].asNumber(), items[3].asNumber()};
    } catch (const Error& e) {
        throw Error(str(what, ": ", e.what()));
    }
}

std::optional<Box> optionalBox(const PyValue& value, const char* what)
{
    if (value.isNone())
        return std::nullopt;
    return toBox(value, what);
}

} // namespace

std::int64_t AcpFrameRecord::frameNumber() const
{
    constexpr std::string_view kPrefix = "frame_", kSuffix = ".jpg";
    if (!startsWith(frameFile, kPrefix) || !endsWith(frameFile, kSuffix))
        return -1;
    const std::string_view digits = std::string_view(frameFile).substr(
        kPrefix.size(), frameFile.size() - kPrefix.size() - kSuffix.size());
    std::int64_t n = -1;
    const auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
    return ec == std::errc() && p == digits.data() + digits.size() && !digits.empty() ? n : -1;
}

AcpFrameRecord parseAcpFrameRecord(const PyValue& value)
{
    const auto& outer = value.items();
    if (outer.size() != 4)
        throw Error(str("ACP record: expected a 4-tuple, got ", outer.size(), " items"));
    const auto& detections = outer[0].items();
    if (detections.size() != 4)
        throw Error(str("ACP record: expected (l_hand, r_hand, objects, object_scores), got ",
                        detections.size(), " items"));
    AcpFrameRecord r;
    r.leftHand = optionalBox(detections[0], "left hand");
    r.rightHand = optionalBox(detections[1], "right hand");
    for (const PyValue& box : detections[2].items())
        r.objects.push_back(toBox(box, "object"));
    for (const PyValue& score : detections[3].items())
        r.objectScores.push_back(score.asNumber());
    if (r.objects.size() != r.objectScores.size())
        throw Error(str("ACP record: ", r.objects.size(), " objects but ", r.objectScores.size(),
                        " object scores"));
    r.videoId = outer[1].asStr();
    r.participantId = outer[2].asStr();
    r.frameFile = outer[3].asStr();
    return r;
}

AcpFrameRecord readAcpFramePickle(const std::filesystem::path& path)
{
    const PyValue value = readPickleFile(path);
    try {
        return parseAcpFrameRecord(value);
    } catch (const Error& e) {
        throw FileError(path, e.what());
    }
}

std::vector<AcpFrameRecord> readAcpMetadataList(const std::filesystem::path& path)
{
    PickleLimits limits;
    limits.maxObjects = std::uint64_t(1) << 28; // a full split holds millions of tuples
    const PyValue value = readPickleFile(path, limits);
    std::vector<AcpFrameRecord> records;
    try {
        for (const PyValue& item : value.items()) {
            records.push_back(parseAcpFrameRecord(item));
        }
    } catch (const Error& e) {
        throw FileError(path, str("entry ", records.size(), ": ", e.what()));
    }
    return records;
}

} // namespace hp::core
