// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/acp/graspclasses.h"

#include "core/base/error.h"
#include "core/base/text.h"
#include "core/eval/gaobenchmark.h"
#include "core/io/csv.h"

#include <algorithm>
#include <set>

namespace hp::ml {

static_assert(kGraspCount == core::kGaoGraspCount);

std::string_view graspName(int index)
{
    if (index < 0 || index >= kGraspCount)
        throw core::InvalidArgument("grasp", core::str("index ", index, " is not in 0..32"));
    return graspNames()[std::size_t(index)];
}

const std::array<std::string_view, kGraspCount>& graspNames() noexcept
{
    // The taxonomy's names are the evaluation's (GAO ids 1..33); index k is id k + 1.
    static const std::array<std::string_view, kGraspCount> names = [] {
        std::array<std::string_view, kGraspCount> out;
        for (int k = 0; k < kGraspCount; ++k)
            out[std::size_t(k)] = core::gaoGraspName(k + 1);
        return out;
    }();
    return names;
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
