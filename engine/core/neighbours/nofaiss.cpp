// SPDX-License-Identifier: GPL-3.0-or-later
// FaissIndex in a build without FAISS (CMake did not find libfaiss-dev): it cannot be built.
#include "core/base/error.h"
#include "core/neighbours/faissindex.h"

namespace hp::core {

struct FaissIndex::Impl {};

bool faissBuiltIn() noexcept
{
    return false;
}

void requireFaiss()
{
    throw Error("handprobe was built without FAISS (install libfaiss-dev and rebuild)");
}

FaissIndex::FaissIndex(std::span<const float>, std::int64_t, int, const std::string&, Feedback&,
                       const std::string&)
{
    requireFaiss();
}

FaissIndex::~FaissIndex() = default;

// An object never exists, so the members below are never called.
std::int64_t FaissIndex::size() const noexcept
{
    return 0;
}

int FaissIndex::dim() const noexcept
{
    return 0;
}

const std::string& FaissIndex::description() const noexcept
{
    static const std::string none;
    return none;
}

int FaissIndex::efConstruction() const noexcept
{
    return -1;
}

void FaissIndex::setParameters(const std::string&) {}

std::vector<NeighbourHit> FaissIndex::search(std::span<const float>, const NeighbourQuery&) const
{
    return {};
}

} // namespace hp::core
