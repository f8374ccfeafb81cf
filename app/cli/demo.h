// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace hp::core {
class Feedback;
}
namespace hp::db {
class Project;
}

namespace hp::app {

struct CommandContext;

/// What each stage of `handprobe demo` works on and reports into.
struct DemoContext {
    std::filesystem::path outDir; ///< the demo folder (project file, synthetic data, outputs)
    db::Project& project;
    core::Feedback& feedback; ///< this stage's share of the demo's progress
    CommandContext& cli;      ///< for runSubcommand(): stages reuse the headless commands
    std::uint64_t seed = 0;
    bool fast = false; ///< --fast: the smallest settings that still run each stage
    /// Lines of the printed summary, in order: {label, value}.
    std::vector<std::pair<std::string, std::string>> summary;
    /// The same results for --json, one key per stage.
    nlohmann::json json = nlohmann::json::object();
};

/// One pipeline stage of the demo. Stages run in ascending `order`:
/// 100 synthesise data, 200 import, 300 mine tracks, 400 train state features, 500 embed and
/// probe, 600 train ACP, 700 infer heatmaps, 800 evaluate.
struct DemoStage {
    int order;
    std::string name;
    std::function<void(DemoContext&)> run;
};

/// Registers a stage from a static object in the file that implements it.
struct DemoStageRegistration {
    explicit DemoStageRegistration(DemoStage stage);
};

/// The registered stages, sorted by order.
const std::vector<DemoStage>& demoStages();

} // namespace hp::app
