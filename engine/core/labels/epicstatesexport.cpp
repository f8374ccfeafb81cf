// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/labels/epicstatesexport.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "core/io/csv.h"
#include "core/io/epic.h"
#include "core/labels/pythonjson.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace hp::core {

std::string epicStatesCsvLine(const EpicStatesCsvRow& r)
{
    std::string out = std::to_string(r.index);
    for (const std::string* field : {&r.object, &r.states, &r.file, &r.split, &r.pid}) {
        out += ',';
        out += csvQuote(*field);
    }
    out += '\n';
    return out;
}

std::string epicStatesCsv(std::span<const EpicStatesCsvRow> rows)
{
    std::string out(kEpicStatesCsvHeader);
    out.reserve(rows.size() * 72 + out.size());
    for (const EpicStatesCsvRow& r : rows)
        out += epicStatesCsvLine(r);
    return out;
}

nlohmann::ordered_json epicStatesEntry(std::optional<std::int64_t> nounClass, std::string_view noun,
                                       std::string_view participant, std::string_view video,
                                       std::int64_t frame,
                                       std::span<const std::array<std::int64_t, 4>> epicBoxes,
                                       const std::array<std::int64_t, 4>& cropBox)
{
    std::string boxes = "[";
    for (std::size_t k = 0; k < epicBoxes.size(); ++k) {
        const auto& b = epicBoxes[k];
        boxes += str(k ? ", " : "", "(", b[0], ", ", b[1], ", ", b[2], ", ", b[3], ")");
    }
    boxes += "]";
    nlohmann::ordered_json entry;
    entry["noun_class"] = nounClass ? nlohmann::ordered_json(*nounClass) : nullptr;
    entry["noun"] = std::string(noun);
    entry["participant_id"] = std::string(participant);
    entry["video_id"] = std::string(video);
    entry["frame"] = frame;
    entry["bounding_boxes"] = boxes;
    entry["bb_epicstates"] = {cropBox[0], cropBox[1], cropBox[2], cropBox[3]};
    return entry;
}

std::array<std::int64_t, 4> epicStatesCropBox(const std::array<double, 4>& box, int width,
                                              int height)
{
    const double cx = (box[0] + box[2]) / 2, cy = (box[1] + box[3]) / 2;
    const double half = 0.6 * std::max(box[2] - box[0], box[3] - box[1]);
    const auto clampTo = [](double v, int hi) {
        return std::int64_t(std::clamp(v, 0.0, double(hi)));
    };
    return {clampTo(std::ceil(cx - half), width - 1), clampTo(std::ceil(cy - half), height - 1),
            clampTo(std::floor(cx + half), width - 1), clampTo(std::floor(cy + half), height - 1)};
}

EpicStatesCropName parseEpicStatesCropName(std::string_view file)
{
    EpicStatesCropName out;
    const auto parts = split(file, '_');
    if (parts.size() >= 3 && parseEpicVideoId(parts[1] + "_" + parts[2]))
        out.video = parts[1] + "_" + parts[2];
    const std::size_t cut = file.rfind('_');
    const std::size_t dot = file.rfind('.');
    if (cut != std::string_view::npos && dot != std::string_view::npos && dot > cut + 1) {
        const std::string_view digits = file.substr(cut + 1, dot - cut - 1);
        if (std::all_of(digits.begin(), digits.end(),
                        [](char c) { return c >= '0' && c <= '9'; }) &&
            digits.size() < 10) {
            out.track = std::string(file.substr(0, cut));
            out.index = parseInt(digits, "crop index");
        }
    }
    return out;
}

std::string epicStatesJson(std::span<const std::pair<std::string, std::string>> entries)
{
    std::unordered_set<std::string_view> seen;
    std::string out = "{";
    for (const auto& [file, entry] : entries) {
        if (!seen.insert(file).second)
            throw InvalidArgument("epic-states.json",
                                  str("crop file '", printable(file), "' listed twice"));
        out += epicStatesJsonMember(file, entry, out.size() == 1);
    }
    out += "}";
    return out;
}

std::string epicStatesJsonMember(std::string_view file, std::string_view entry, bool first)
{
    std::string out = first ? "" : ", ";
    out += pythonJsonDumps(std::string(file));
    out += ": ";
    out += entry;
    return out;
}

} // namespace hp::core
