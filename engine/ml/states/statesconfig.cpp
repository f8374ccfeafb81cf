// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/states/statesconfig.h"

#include "core/base/error.h"
#include "core/base/text.h"

#include <nlohmann/json.hpp>

namespace hp::ml {

std::string_view methodName(StatesMethod method) noexcept
{
    switch (method) {
    case StatesMethod::Tsc:
        return "tsc";
    case StatesMethod::TscOhc:
        return "tsc+ohc";
    case StatesMethod::SimClr:
        return "simclr";
    case StatesMethod::Tcn:
        return "tcn";
    case StatesMethod::SimClrTcn:
        return "simclr+tcn";
    }
    return "tsc";
}

StatesMethod parseStatesMethod(std::string_view text, std::string_view what)
{
    const std::string t = core::toLower(core::trim(text));
    for (StatesMethod m : {StatesMethod::Tsc, StatesMethod::TscOhc, StatesMethod::SimClr,
                           StatesMethod::Tcn, StatesMethod::SimClrTcn})
        if (t == methodName(m))
            return m;
    throw core::InvalidArgument(std::string(what),
                                core::str("unknown method '", core::printable(text),
                                          "' (tsc, tsc+ohc, simclr, tcn or simclr+tcn)"));
}

int TrainConfig::effectiveMaxBatches() const noexcept
{
    if (maxBatches > 0)
        return maxBatches;
    return method == StatesMethod::Tcn ? 1024 : 512;
}

int TrainConfig::effectiveCheckpointEvery() const noexcept
{
    if (checkpointEvery > 0)
        return checkpointEvery;
    return method == StatesMethod::Tcn ? 1 : 10;
}

void TrainConfig::validate() const
{
    auto check = [](bool ok, const char* name, const std::string& reason) {
        if (!ok)
            throw core::InvalidArgument(name, reason);
    };
    check(epochs >= 1 && epochs <= 100000, "--epochs", "must be 1..100000");
    check(batch >= 2 && batch <= 65536, "--batch", "must be 2..65536 (NT-Xent needs pairs)");
    check(imageSize >= 32 && imageSize <= 1024, "--image-size", "must be 32..1024 pixels");
    check(lr > 0 && lr < 10, "--lr", "must be in (0, 10)");
    check(device == "cpu" || device == "cuda", "--device", "must be cpu or cuda");
    check(threads >= 0 && threads <= 1024, "--threads", "must be 0..1024");
    check(workers >= 1 && workers <= 64, "--workers", "must be 1..64");
    check(queueDepth >= 1 && queueDepth <= 64, "--queue", "must be 1..64");
    check(maxBatches >= 0, "--max-batches", "must be >= 0");
    check(checkpointEvery >= 0, "--checkpoint-every", "must be >= 0");
    check(keepEvery >= 0, "--keep-every", "must be >= 0");
}

std::string TrainConfig::toJson() const
{
    const nlohmann::json j = {
        {"method", methodName(method)},
        {"trunk", resnetName(depth)},
        {"epochs", epochs},
        {"batch", batch},
        {"image_size", imageSize},
        {"lr", lr},
        {"seed", seed},
        {"device", device},
        {"threads", threads},
        {"workers", workers},
        {"queue", queueDepth},
        {"init", init},
        {"max_batches", maxBatches},
        {"checkpoint_every", checkpointEvery},
        {"keep_every", keepEvery},
        {"cache_bytes", cacheBytes},
    };
    return j.dump();
}

TrainConfig TrainConfig::fromJson(std::string_view text)
{
    TrainConfig c;
    try {
        const nlohmann::json j = nlohmann::json::parse(text);
        if (!j.is_object())
            throw core::InvalidArgument("config", "is not a JSON object");
        if (j.contains("method"))
            c.method = parseStatesMethod(j.at("method").get<std::string>(), "config.method");
        if (j.contains("trunk"))
            c.depth = parseResNetDepth(j.at("trunk").get<std::string>(), "config.trunk");
        c.epochs = j.value("epochs", c.epochs);
        c.batch = j.value("batch", c.batch);
        c.imageSize = j.value("image_size", c.imageSize);
        c.lr = j.value("lr", c.lr);
        c.seed = j.value("seed", c.seed);
        c.device = j.value("device", c.device);
        c.threads = j.value("threads", c.threads);
        c.workers = j.value("workers", c.workers);
        c.queueDepth = j.value("queue", c.queueDepth);
        c.init = j.value("init", c.init);
        c.maxBatches = j.value("max_batches", c.maxBatches);
        c.checkpointEvery = j.value("checkpoint_every", c.checkpointEvery);
        c.keepEvery = j.value("keep_every", c.keepEvery);
        c.cacheBytes = j.value("cache_bytes", c.cacheBytes);
    } catch (const nlohmann::json::exception& e) {
        throw core::InvalidArgument("config", std::string("malformed JSON: ") + e.what());
    }
    c.validate();
    return c;
}

} // namespace hp::ml
