// SPDX-License-Identifier: GPL-3.0-or-later
// Compiled with -mavx2 -mfma (see CMakeLists.txt); only reached after a CPU check.
#include "core/neighbours/dotkernel.h"

#include <immintrin.h>

namespace hp::core::detail {
namespace {

inline float horizontalSum(__m256 v)
{
    const __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
    const __m128 h = _mm_add_ps(s, _mm_movehl_ps(s, s));
    return _mm_cvtss_f32(_mm_add_ss(h, _mm_shuffle_ps(h, h, 1)));
}

} // namespace

bool hasAvx2Fma() noexcept
{
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}

void dotRowsAvx2(const float* x, const float* q, std::int64_t rows, int dim, float* out)
{
    const int blocks = dim / 32 * 32;
    for (std::int64_t r = 0; r < rows; ++r) {
        const float* p = x + r * dim;
        // Four independent accumulators keep the FMA pipeline full while streaming the row.
        __m256 a0 = _mm256_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
        int i = 0;
        for (; i < blocks; i += 32) {
            a0 = _mm256_fmadd_ps(_mm256_loadu_ps(p + i), _mm256_loadu_ps(q + i), a0);
            a1 = _mm256_fmadd_ps(_mm256_loadu_ps(p + i + 8), _mm256_loadu_ps(q + i + 8), a1);
            a2 = _mm256_fmadd_ps(_mm256_loadu_ps(p + i + 16), _mm256_loadu_ps(q + i + 16), a2);
            a3 = _mm256_fmadd_ps(_mm256_loadu_ps(p + i + 24), _mm256_loadu_ps(q + i + 24), a3);
        }
        float sum = horizontalSum(_mm256_add_ps(_mm256_add_ps(a0, a1), _mm256_add_ps(a2, a3)));
        for (; i < dim; ++i)
            sum += p[i] * q[i];
        out[r] = sum;
    }
}

} // namespace hp::core::detail
