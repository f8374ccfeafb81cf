// SPDX-License-Identifier: GPL-3.0-or-later
// Where the parts of a sharded batch run (`--shard K/N`) go, and the small JSON manifest each
// part writes so `handprobe merge-shards` can check that the parts belong together.
#pragma once

#include "core/base/shard.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string_view>

namespace hp::app {

/// `file` itself for the whole job (1/1), otherwise `file` with ".shardKofN" before its
/// extension: emb.npy -> emb.shard3of4.npy. Every shard of a job array can then be given
/// the same command line.
std::filesystem::path shardedPath(const std::filesystem::path& file, const core::Shard& shard);

/// The manifest beside a part output: emb.shard3of4.npy -> emb.shard3of4.part.json.
std::filesystem::path partManifestPath(const std::filesystem::path& partOutput);

/// Writes `manifest` (an object) atomically with "kind" and "shard" ("K/N") added.
/// Throws core::FileError.
void writePartManifest(const std::filesystem::path& file, std::string_view kind,
                       const core::Shard& shard, nlohmann::json manifest);

/// Reads a manifest written by writePartManifest(); `shard` gets its "K/N". Throws
/// core::FileError naming the file when it is missing, not JSON, of another kind or without a
/// valid shard.
nlohmann::json readPartManifest(const std::filesystem::path& file, std::string_view kind,
                                core::Shard& shard);

} // namespace hp::app
