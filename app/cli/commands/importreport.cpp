// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/commands/importreport.h"

#include "app/cli/consolefeedback.h"

#include <ostream>

using nlohmann::json;

namespace hp::app {

ImportReport::ImportReport(std::string what)
    : m_what(std::move(what))
{
}

void ImportReport::added(const std::string& input, json detail)
{
    detail["input"] = input;
    m_added.push_back(std::move(detail));
}

void ImportReport::skipped(const std::string& input, const std::string& reason)
{
    m_skipped.push_back({{"input", input}, {"reason", reason}});
}

void ImportReport::rejected(CommandContext& ctx, const std::string& input,
                            const std::string& reason)
{
    ctx.feedback.finishLine();
    ctx.err << "rejected " << input << ": " << reason << "\n";
    m_rejected.push_back({{"input", input}, {"reason", reason}});
}

void ImportReport::count(const std::string& key, std::int64_t n)
{
    m_totals[key] = m_totals.value(key, 0) + n;
}

int ImportReport::finish(CommandContext& ctx) const
{
    ctx.feedback.finishLine();
    if (ctx.json) {
        ctx.printJson({{"import", m_what},
                       {"added", m_added},
                       {"skipped", m_skipped},
                       {"rejected", m_rejected},
                       {"not_tried", m_notTried},
                       {"totals", m_totals}});
    } else {
        ctx.out << "import " << m_what << ": " << m_added.size() << " added, " << m_skipped.size()
                << " skipped, " << m_rejected.size() << " rejected";
        for (const auto& [key, value] : m_totals.items())
            ctx.out << ", " << value.get<std::int64_t>() << " " << key;
        ctx.out << "\n";
        for (const json& s : m_skipped)
            ctx.out << "  skipped " << s["input"].get<std::string>() << ": "
                    << s["reason"].get<std::string>() << "\n";
        for (const json& r : m_rejected)
            ctx.out << "  rejected " << r["input"].get<std::string>() << ": "
                    << r["reason"].get<std::string>() << "\n";
        if (m_notTried > 0)
            ctx.out << "  stopped at the first rejection: " << m_notTried
                    << " inputs not tried (--keep-going imports them)\n";
    }
    return m_rejected.empty() ? 0 : 1;
}

int ImportReport::stopAfter(CommandContext& ctx, std::size_t notTried)
{
    m_notTried = notTried;
    return finish(ctx);
}

} // namespace hp::app
