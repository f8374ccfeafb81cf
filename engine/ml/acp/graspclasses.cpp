// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/acp/graspclasses.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "core/io/csv.h"

#include <algorithm>
#include <set>

namespace hp::ml {
namespace {

constexpr std::array<std::string_view, kGraspCount> kNames = {
    "Large Diameter",
    "Small Diameter",
    "Medium Wrap",
    "Adducted Thumb",
    "Light Tool",
    "Prismatic 4 Finger",
    "Prismatic 3 Finger",
    "Prismatic 2 Finger",
    "Palmar Pinch",
    "Power Disk",
    "Power Sphere",
    "Precision Disk",
    "Precision Sphere",
    "Tripod",
    "Fixed Hook",
    "Lateral",
    "Index Finger Extension",
    "Extension Type",
    "Distal",
    "Writing Tripod",
    "Tripod Variation",
    "Parallel Extension",
    "Adduction Grip",
    "Tip Pinch",
    "Lateral Tripod",
    "Sphere 4-Finger",
    "Quadpod",
    "Sphere 3-Finger",
    "Stick",
    "Palmar",
    "Ring",
    "Ventral",
    "Inferior Pincer",
};

} // namespace

std::string_view graspName(int index)
{
    if (index < 0 || index >= kGraspCount)
        throw core::InvalidArgument("grasp", core::str("index ", index, " is not in 0..32"));
    return kNames[std::size_t(index)];
}

const std::array<std::string_view, kGraspCount>& graspNames() noexcept
{
    return kNames;
}

const std::vector<std::string>& gun71Labels()
{
    static const std::vector<std::string> labels = [] {
        std::vector<std::string> out;
        for (int g = 1; g <= 73; ++g)
            if (g != 50 && g != 61)
                out.push_back(core::str(g < 10 ? "G0" : "G", g));
        return out;
    }();
    return labels;
}

std::optional<int> gun71Index(std::string_view label)
{
    const auto& labels = gun71Labels();
    const auto it = std::lower_bound(labels.begin(), labels.end(), label);
    if (it == labels.end() || *it != label)
        return std::nullopt;
    return int(it - labels.begin());
}

std::vector<std::string> readGun71CsvLabels(const std::filesystem::path& csv)
{
    const core::CsvTable table = core::CsvTable::read(csv, std::uint64_t(64) << 20);
    const std::size_t column = table.column("grasp");
    std::set<std::string> labels;
    for (const core::CsvRow& row : table.rows())
        labels.insert(row.fields[column]);
    return {labels.begin(), labels.end()};
}

} // namespace hp::ml
