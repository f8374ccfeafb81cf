// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to hp_core_neighbours: the row-times-query kernels.
#pragma once

#include <cstdint>

namespace hp::core::detail {

/// out[r] = Σ_i x[r·dim + i]·q[i] for r < rows, with AVX2/FMA (compiled for that ISA only;
/// call it when hasAvx2Fma()).
void dotRowsAvx2(const float* x, const float* q, std::int64_t rows, int dim, float* out);
bool hasAvx2Fma() noexcept;

} // namespace hp::core::detail
