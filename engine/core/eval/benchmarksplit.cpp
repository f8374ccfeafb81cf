// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/eval/benchmarksplit.h"

#include "core/base/error.h"
#include "core/base/files.h"
#include "core/base/text.h"

#include <nlohmann/json.hpp>

namespace hp::core {

std::vector<std::string> readBenchmarkSplit(const std::filesystem::path& framesJson,
                                            std::string_view split, std::string_view extension)
{
    if (split != "val" && split != "test")
        throw InvalidArgument("--split", str("expected val or test, got '", printable(split), "'"));
    nlohmann::json json;
    try {
        json = nlohmann::json::parse(readFile(framesJson, std::uint64_t(64) << 20));
    } catch (const nlohmann::json::exception& e) {
        throw FileError(framesJson, str("not valid JSON: ", e.what()));
    }
    const std::string key = std::string(split) + "_images";
    if (!json.is_object() || !json.contains(key) || !json[key].is_array())
        throw FileError(framesJson, "no '" + key + "' list (expected annotated_frames.json)");
    std::vector<std::string> frames;
    for (const nlohmann::json& name : json[key]) {
        if (!name.is_string())
            throw FileError(framesJson, "'" + key + "' holds a non-string entry");
        std::string frame = name.get<std::string>();
        if (endsWith(frame, extension))
            frame.resize(frame.size() - extension.size());
        if (frame.empty() || frame.find('/') != std::string::npos || frame == "." || frame == "..")
            throw FileError(framesJson, "invalid frame name '" + printable(frame) + "'");
        frames.push_back(std::move(frame));
    }
    if (frames.empty())
        throw FileError(framesJson, "'" + key + "' is empty");
    return frames;
}

} // namespace hp::core
