// SPDX-License-Identifier: GPL-3.0-or-later
// The summary every `handprobe import ...` command prints (shared by importcommands.cpp and
// annotatecommands.cpp).
#pragma once

#include "app/cli/command.h"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

namespace hp::app {

/// What one import did: added, skipped (with why) and rejected (with why) inputs. Prints
/// "import <what>: N added, N skipped, N rejected, <totals>" and the reasons, or --json.
class ImportReport {
public:
    explicit ImportReport(std::string what);

    void added(const std::string& input, nlohmann::json detail = nlohmann::json::object());
    void skipped(const std::string& input, const std::string& reason);
    /// Also prints "rejected <input>: <reason>" on stderr at once.
    void rejected(CommandContext& ctx, const std::string& input, const std::string& reason);
    /// Totals shown in the summary line ("frames": 1234).
    void count(const std::string& key, std::int64_t n);

    /// Prints the summary; 1 when anything was rejected.
    int finish(CommandContext& ctx) const;
    /// finish() for an import that stopped at a rejection (no --keep-going): the summary
    /// also says that `notTried` inputs after it were not tried (JSON: "not_tried").
    int stopAfter(CommandContext& ctx, std::size_t notTried);

private:
    std::string m_what;
    nlohmann::json m_added = nlohmann::json::array();
    nlohmann::json m_skipped = nlohmann::json::array();
    nlohmann::json m_rejected = nlohmann::json::array();
    nlohmann::json m_totals = nlohmann::json::object();
    std::size_t m_notTried = 0;
};

} // namespace hp::app
