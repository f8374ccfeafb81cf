// SPDX-License-Identifier: GPL-3.0-or-later
// The grasp taxonomy ACP predicts (reference §5.6) and the GUN-71 label list it is read from
// (§5.5).
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hp::ml {

/// Grasps ACP predicts: the 33 grasps of Feix et al., GUN-71 labels G01..G33.
inline constexpr int kGraspCount = 33;
/// Classes of the GUN-71 classifier: G01..G73 without G50 and G61.
inline constexpr int kGun71ClassCount = 71;

/// The name of grasp `index` (0-based output index; GAO's 1-based tax id g is index g-1):
/// graspName(0) == "Large Diameter", graspName(32) == "Inferior Pincer". Throws
/// core::InvalidArgument outside [0, 33).
std::string_view graspName(int index);

/// Every grasp name in output order.
const std::array<std::string_view, kGraspCount>& graspNames() noexcept;

/// The 71 GUN-71 labels in class-index order ("G01", ..., "G49", "G51", ..., "G60", "G62", ...,
/// "G73"), the sorted unique labels of the reference's GUN71_train.pkl. Index i < 33 is grasp i.
const std::vector<std::string>& gun71Labels();

/// The class index of a GUN-71 label ("G07" -> 6, "G51" -> 49), or nullopt when the text is not
/// one of the 71 labels.
std::optional<int> gun71Index(std::string_view label);

/// The sorted unique labels of the `grasp` column of a GUN-71 CSV (`file,grasp,subject,object`,
/// the layout of acp-demo/gun71_train.csv). Throws core::FileError naming the file and line
/// when it is missing, has no `grasp` column or a row with too few fields.
std::vector<std::string> readGun71CsvLabels(const std::filesystem::path& csv);

} // namespace hp::ml
