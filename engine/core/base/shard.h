// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <string_view>

namespace hp::core {

/// Part K of N of a batch job (`--shard K/N`, K = 1..N): N independent processes, each given
/// one K, together cover every work item exactly once.
struct Shard {
    int index = 1; ///< K, 1-based (as job arrays number their tasks)
    int count = 1; ///< N; 1 means the whole job

    bool whole() const noexcept { return count == 1; }
    /// Whether the work item named `key` (a video id, a frame name) is this shard's. Depends
    /// on the key alone (a 64-bit hash modulo N), not on which other items exist, so shards of
    /// projects that differ in a few videos still agree on the rest. Thread-safe.
    bool contains(std::string_view key) const noexcept;
    /// "K/N".
    std::string text() const;
};

/// Parses "K/N" with 1 <= K <= N <= 100000. Throws InvalidArgument naming the text.
Shard parseShard(std::string_view text);

} // namespace hp::core
