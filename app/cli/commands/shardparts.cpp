// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/commands/shardparts.h"

#include "core/base/error.h"
#include "core/base/files.h"
#include "core/base/text.h"

namespace fs = std::filesystem;

namespace hp::app {
namespace {

/// A manifest is a few KB to a few MB (a list of names); anything larger is not one.
constexpr std::uint64_t kMaxManifestBytes = std::uint64_t(256) << 20;

} // namespace

fs::path shardedPath(const fs::path& file, const core::Shard& shard)
{
    if (shard.whole())
        return file;
    fs::path out = file;
    out.replace_filename(core::str(file.stem().string(), ".shard", shard.index, "of", shard.count,
                                   file.extension().string()));
    return out;
}

fs::path partManifestPath(const fs::path& partOutput)
{
    fs::path p = partOutput;
    p.replace_extension(".part.json");
    return p;
}

void writePartManifest(const fs::path& file, std::string_view kind, const core::Shard& shard,
                       nlohmann::json manifest)
{
    manifest["kind"] = kind;
    manifest["shard"] = shard.text();
    core::writeFileAtomic(file, manifest.dump(1) + "\n");
}

nlohmann::json readPartManifest(const fs::path& file, std::string_view kind, core::Shard& shard)
{
    if (!fs::exists(file))
        throw core::FileError(file, "missing (the part's manifest: did that shard finish?)");
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(core::readFile(file, kMaxManifestBytes));
    } catch (const nlohmann::json::exception& e) {
        throw core::FileError(file, core::str("not a part manifest: ", e.what()));
    }
    if (!j.is_object() || !j.contains("kind") || !j["kind"].is_string() || !j.contains("shard") ||
        !j["shard"].is_string())
        throw core::FileError(file, "not a part manifest (no kind and shard)");
    if (j["kind"].get<std::string>() != kind)
        throw core::FileError(file, core::str("is a part of `", j["kind"].get<std::string>(),
                                              "`, not of `", kind, "`"));
    try {
        shard = core::parseShard(j["shard"].get<std::string>());
    } catch (const core::Error& e) {
        throw core::FileError(file, e.what());
    }
    return j;
}

} // namespace hp::app
