#include "rbslam/mono/translation_votes.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "rbslam/geometry/numeric.h"

#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && !defined(__clang__) && \
    defined(__OPTIMIZE__)
#include <immintrin.h>
#endif

namespace rbslam::mono {
namespace {

// atan(x)·4/π on [-1, 1]: x·(1 + (1 - |x|)(0.31157 + 0.08442|x|)), from the approximation
// atan(x) ≈ πx/4 - x(|x| - 1)(0.2447 + 0.0663|x|) (max error 0.0015 rad ≈ 0.09°).
// Clamp to [-1, 1] without fminf/fmaxf (library calls without -ffinite-math-only).
inline float ClampUnit(float x) {
  const float lo = x < -1.0f ? -1.0f : x;
  return lo > 1.0f ? 1.0f : lo;
}

inline float EqualAngle(float x) {
  const float a = std::fabs(x);
  return x * (1.0f + (1.0f - a) * (0.31157f + 0.08442f * a));
}

}  // namespace

TranslationVotes::TranslationVotes() {
  for (std::uint32_t k = 0; k < kMaxBins; ++k) counts_[k] = 0;
}

Status TranslationVotes::ConfigureSide(std::int32_t side) {
  if (side < kMinSide || side > kMaxSide) return Status::InvalidArgument();
  side_ = side;
  return Status::Ok();
}

Status TranslationVotes::ConfigureBinWidth(float bin_rad) {
  if (!IsFinite(bin_rad) || bin_rad <= 0.0f) return Status::InvalidArgument();
  const float cells = std::ceil(Constants<float>::kHalfPi / bin_rad - 1e-4f);
  std::int32_t side = cells > static_cast<float>(kMaxSide) ? kMaxSide
                                                           : static_cast<std::int32_t>(cells);
  if (side < kMinSide) side = kMinSide;
  side_ = side;
  return Status::Ok();
}

namespace {

// Pass 1 of VotePairs: the bin of every pair (Eq. 5). Branch-free (masks and arithmetic
// selects) and blocked by kVoteBlock with zero-padded inputs, so the compiler vectorises it
// without a scalar epilogue. On x86-64 Linux (GCC) it is also compiled for AVX2, and an
// AVX-512 intrinsics kernel (PairBinsAvx512) does the same operations by hand; the best version
// is picked once at run time; elsewhere it is the baseline ISA's code. Optimised builds only:
// unoptimised, the intrinsics spill every vector (a ~13 KB frame).
#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && !defined(__clang__) && \
    defined(__OPTIMIZE__)
#define RBSLAM_VOTE_MULTIVERSION 1
#endif

inline __attribute__((always_inline)) std::int32_t PairBinsBody(const NormalSet& normals,
                                                                std::int32_t side,
                                                                std::uint16_t* pair_bins) {
  const std::int32_t n = normals.count;
  const float half_side = 0.5f * static_cast<float>(side);
  const std::int32_t face_cells = side * side;
  const std::int32_t skip_bin = 3 * face_cells;
  const float par = normals.parallel_sin_sq;
  const float* nx = normals.x;
  const float* ny = normals.y;
  const float* nz = normals.z;
  const float* nsq = normals.squared;
  const std::int32_t* zero = normals.zero;
  std::uint16_t* out = pair_bins;
  for (std::int32_t i = 0; i + 1 < n; ++i) {
    const float ax = nx[i];
    const float ay = ny[i];
    const float az = nz[i];
    const float thr = par * nsq[i];
    const std::int32_t zi = zero[i];
    const std::int32_t m = n - i - 1;
    const float* bx = nx + i + 1;
    const float* by = ny + i + 1;
    const float* bz = nz + i + 1;
    const float* bsq = nsq + i + 1;
    const std::int32_t* bzero = zero + i + 1;
    for (std::int32_t k0 = 0; k0 < m; k0 += kVoteBlock) {
      for (std::int32_t l = 0; l < kVoteBlock; ++l) {
        const std::int32_t k = k0 + l;
        const float tx = ay * bz[k] - az * by[k];
        const float ty = az * bx[k] - ax * bz[k];
        const float tz = ax * by[k] - ay * bx[k];
        const float fx = std::fabs(tx);
        const float fy = std::fabs(ty);
        const float fz = std::fabs(tz);
        const bool x_major = (fx >= fy) & (fx >= fz);
        const bool z_major = !x_major & (fz > fy);
        // Face x: (y, z) / x; face y: (x, z) / y; face z: (x, y) / z (selects become blends).
        const float major = x_major ? tx : (z_major ? tz : ty);
        const float minor_u = x_major ? ty : tx;
        const float minor_v = z_major ? ty : tz;
        const float safe_major = std::fabs(major) > 1e-30f ? major : 1.0f;
        // |minor| ≤ |major|, so |u|, |v| ≤ 1 (up to one rounding, absorbed by the min / the
        // truncation toward zero below).
        const float inv = 1.0f / safe_major;
        const float u = minor_u * inv;
        const float v = minor_v * inv;
        const std::int32_t iu =
            std::min(static_cast<std::int32_t>((EqualAngle(u) + 1.0f) * half_side), side - 1);
        const std::int32_t iv =
            std::min(static_cast<std::int32_t>((EqualAngle(v) + 1.0f) * half_side), side - 1);
        const std::int32_t face = x_major ? 0 : (z_major ? 2 : 1);
        const std::int32_t bin = face * face_cells + iu * side + iv;
        const float t2 = tx * tx + ty * ty + tz * tz;
        const std::int32_t ill = static_cast<std::int32_t>(t2 <= thr * bsq[k]);
        const std::int32_t skip = -((zi | bzero[k]) | ill);
        // Skipped pairs go to one of kVoteBlock dummy bins (by lane), so that their counts do
        // not form one long store-to-load dependency chain in pass 2.
        out[k] = static_cast<std::uint16_t>((bin & ~skip) | ((skip_bin + l) & skip));
      }
    }
    out += m;  // the padded tail is overwritten by the next row (or lies past the end)
  }
  return static_cast<std::int32_t>(out - pair_bins);
}

#if defined(RBSLAM_VOTE_MULTIVERSION)
// GCC 12's avx512fintrin.h seeds some results with _mm512_undefined_*(): a known false
// -Wmaybe-uninitialized inside the intrinsics, silenced for the AVX-512 kernel only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#define RBSLAM_AVX512 __attribute__((target("avx512f"), always_inline)) inline
// (EqualAngle(x) + 1)·half_side truncated, at most side - 1: one face-axis cell, operation by
// operation as in PairBinsBody.
RBSLAM_AVX512 __m512i Cell512(__m512 x, __m512 half_side, __m512i last_cell) {
  const __m512 one = _mm512_set1_ps(1.0f);
  const __m512 a = _mm512_abs_ps(x);
  const __m512 poly =
      _mm512_add_ps(_mm512_set1_ps(0.31157f), _mm512_mul_ps(_mm512_set1_ps(0.08442f), a));
  const __m512 warped =
      _mm512_mul_ps(x, _mm512_add_ps(one, _mm512_mul_ps(_mm512_sub_ps(one, a), poly)));
  const __m512 w = _mm512_mul_ps(_mm512_add_ps(warped, one), half_side);
  return _mm512_min_epi32(_mm512_cvttps_epi32(w), last_cell);
}
#undef RBSLAM_AVX512

// AVX-512 by hand: GCC vectorises the portable body for AVX-512 with 256-bit vectors only.
// The same operations in the same order as PairBinsBody, so the bins are bit-identical (tested
// against PairBinsPortable). That relies on -ffp-contract=off (RBSLAM_SAME_BITS, set for the
// whole core by cmake/RbslamOptions.cmake): GCC lowers _mm512_mul_ps / _mm512_add_ps to plain
// vector operators, which a build with contraction on could fuse here but not in the body.
__attribute__((target("avx512f"))) std::int32_t PairBinsAvx512(const NormalSet& normals,
                                                               std::int32_t side,
                                                               std::uint16_t* pair_bins) {
  static_assert(kVoteBlock == 16, "one 512-bit vector of floats per block");
  const std::int32_t n = normals.count;
  const std::int32_t face_cells = side * side;
  const __m512 half_side = _mm512_set1_ps(0.5f * static_cast<float>(side));
  const __m512 one = _mm512_set1_ps(1.0f);
  const __m512 tiny = _mm512_set1_ps(1e-30f);
  const __m512i last_cell = _mm512_set1_epi32(side - 1);
  const __m512i side_v = _mm512_set1_epi32(side);
  const __m512i face_cells_v = _mm512_set1_epi32(face_cells);
  const __m512i face1 = _mm512_set1_epi32(1);
  const __m512i face2 = _mm512_set1_epi32(2);
  const __m512i skip_lanes = _mm512_add_epi32(
      _mm512_set1_epi32(3 * face_cells),
      _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
  std::uint16_t* out = pair_bins;
  for (std::int32_t i = 0; i + 1 < n; ++i) {
    const __m512 ax = _mm512_set1_ps(normals.x[i]);
    const __m512 ay = _mm512_set1_ps(normals.y[i]);
    const __m512 az = _mm512_set1_ps(normals.z[i]);
    const __m512 thr = _mm512_set1_ps(normals.parallel_sin_sq * normals.squared[i]);
    const __mmask16 zi = normals.zero[i] != 0 ? static_cast<__mmask16>(0xFFFF) : 0;
    const std::int32_t m = n - i - 1;
    for (std::int32_t k0 = 0; k0 < m; k0 += kVoteBlock) {
      const std::int32_t j = i + 1 + k0;
      const __m512 bx = _mm512_loadu_ps(normals.x + j);
      const __m512 by = _mm512_loadu_ps(normals.y + j);
      const __m512 bz = _mm512_loadu_ps(normals.z + j);
      const __m512 tx = _mm512_sub_ps(_mm512_mul_ps(ay, bz), _mm512_mul_ps(az, by));
      const __m512 ty = _mm512_sub_ps(_mm512_mul_ps(az, bx), _mm512_mul_ps(ax, bz));
      const __m512 tz = _mm512_sub_ps(_mm512_mul_ps(ax, by), _mm512_mul_ps(ay, bx));
      const __m512 fx = _mm512_abs_ps(tx);
      const __m512 fy = _mm512_abs_ps(ty);
      const __m512 fz = _mm512_abs_ps(tz);
      const __mmask16 x_major = _mm512_cmp_ps_mask(fx, fy, _CMP_GE_OQ) &
                                _mm512_cmp_ps_mask(fx, fz, _CMP_GE_OQ);
      const __mmask16 z_major =
          static_cast<__mmask16>(~x_major) & _mm512_cmp_ps_mask(fz, fy, _CMP_GT_OQ);
      const __m512 major =
          _mm512_mask_blend_ps(x_major, _mm512_mask_blend_ps(z_major, ty, tz), tx);
      const __m512 minor_u = _mm512_mask_blend_ps(x_major, tx, ty);
      const __m512 minor_v = _mm512_mask_blend_ps(z_major, tz, ty);
      const __m512 safe_major = _mm512_mask_blend_ps(
          _mm512_cmp_ps_mask(_mm512_abs_ps(major), tiny, _CMP_GT_OQ), one, major);
      const __m512 inv = _mm512_div_ps(one, safe_major);
      const __m512i iu = Cell512(_mm512_mul_ps(minor_u, inv), half_side, last_cell);
      const __m512i iv = Cell512(_mm512_mul_ps(minor_v, inv), half_side, last_cell);
      const __m512i face =
          _mm512_maskz_mov_epi32(static_cast<__mmask16>(~x_major),
                                 _mm512_mask_blend_epi32(z_major, face1, face2));
      const __m512i bin = _mm512_add_epi32(
          _mm512_add_epi32(_mm512_mullo_epi32(face, face_cells_v), _mm512_mullo_epi32(iu, side_v)),
          iv);
      const __m512 t2 = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(tx, tx), _mm512_mul_ps(ty, ty)),
                                      _mm512_mul_ps(tz, tz));
      const __mmask16 ill = _mm512_cmp_ps_mask(
          t2, _mm512_mul_ps(thr, _mm512_loadu_ps(normals.squared + j)), _CMP_LE_OQ);
      const __mmask16 bzero = _mm512_test_epi32_mask(
          _mm512_loadu_si512(normals.zero + j), _mm512_set1_epi32(-1));
      const __mmask16 skip = static_cast<__mmask16>(zi | bzero | ill);
      const __m512i bins = _mm512_mask_blend_epi32(skip, bin, skip_lanes);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + k0), _mm512_cvtepi32_epi16(bins));
    }
    out += m;
  }
  return static_cast<std::int32_t>(out - pair_bins);
}
#pragma GCC diagnostic pop
__attribute__((target("avx2,fma"))) std::int32_t PairBinsAvx2(const NormalSet& normals,
                                                              std::int32_t side,
                                                              std::uint16_t* bins) {
  return PairBinsBody(normals, side, bins);
}
#endif

// The pass-1 version for this CPU: 2 AVX-512, 1 AVX2, 0 the portable body (decided once).
int VoteIsa() {
#if defined(RBSLAM_VOTE_MULTIVERSION)
  static const int isa =
      __builtin_cpu_supports("avx512f") ? 2 : (__builtin_cpu_supports("avx2") ? 1 : 0);
  return isa;
#else
  return 0;
#endif
}

std::int32_t PairBins(const NormalSet& normals, std::int32_t side, std::uint16_t* bins) {
#if defined(RBSLAM_VOTE_MULTIVERSION)
  const int isa = VoteIsa();
  if (isa == 2) return PairBinsAvx512(normals, side, bins);
  if (isa == 1) return PairBinsAvx2(normals, side, bins);
#endif
  return PairBinsBody(normals, side, bins);
}

}  // namespace

namespace internal {
std::int32_t PairBinsPortable(const NormalSet& normals, std::int32_t side,
                              std::uint16_t* pair_bins) {
  return PairBinsBody(normals, side, pair_bins);
}
std::int32_t PairBinsDispatched(const NormalSet& normals, std::int32_t side,
                                std::uint16_t* pair_bins) {
  return PairBins(normals, side, pair_bins);
}
const char* PairBinsIsa() {
  const char* const names[] = {"baseline (auto-vectorised)", "avx2 (auto-vectorised)",
                               "avx512f (intrinsics)"};
  return names[VoteIsa()];
}
}  // namespace internal

VotePeak TranslationVotes::VotePairs(const NormalSet& normals, std::uint16_t* pair_bins) {
  const std::int32_t skip_bin = 3 * side_ * side_;
  const std::int32_t pairs = PairBins(normals, side_, pair_bins);

  // Pass 2: count, tracking the running peak (the final peak is the running maximum). Then
  // clear, so the table is all-zero again at the end.
  VotePeak peak;
  const std::uint16_t skip16 = static_cast<std::uint16_t>(skip_bin);
  for (std::int32_t k = 0; k < pairs; ++k) {
    const std::uint16_t b = pair_bins[k];
    const std::uint16_t c = ++counts_[b];
    if (c > peak.count && b < skip16) {
      peak.count = c;
      peak.bin = b;
    }
  }
  // Clear: the whole table by memset when its ~32-byte stores are fewer than one scalar store
  // per pair (32·pairs > table bytes), else exactly the touched bins.
  const std::uint32_t table_bytes = static_cast<std::uint32_t>(skip_bin + kVoteBlock) * 2u;
  if (static_cast<std::uint32_t>(pairs) * 32u > table_bytes) {
    std::memset(counts_, 0, table_bytes);
  } else {
    for (std::int32_t k = 0; k < pairs; ++k) counts_[pair_bins[k]] = 0;
  }
  return peak;
}

std::uint16_t TranslationVotes::BinOf(const Vec3f& t) const {
  const float fx = std::fabs(t.x());
  const float fy = std::fabs(t.y());
  const float fz = std::fabs(t.z());
  const bool x_major = fx >= fy && fx >= fz;
  const bool z_major = !x_major && fz > fy;  // same tie-breaking as the kernel
  const float major = x_major ? t.x() : (z_major ? t.z() : t.y());
  const float mu = x_major ? t.y() : t.x();
  const float mv = z_major ? t.y() : t.z();
  const std::int32_t face = x_major ? 0 : (z_major ? 2 : 1);
  const float inv = 1.0f / (std::fabs(major) > 1e-30f ? major : 1.0f);
  const float u = ClampUnit(mu * inv);
  const float v = ClampUnit(mv * inv);
  const float half_side = 0.5f * static_cast<float>(side_);
  std::int32_t iu = static_cast<std::int32_t>((EqualAngle(u) + 1.0f) * half_side);
  std::int32_t iv = static_cast<std::int32_t>((EqualAngle(v) + 1.0f) * half_side);
  iu = iu < side_ ? iu : side_ - 1;
  iv = iv < side_ ? iv : side_ - 1;
  return static_cast<std::uint16_t>(face * side_ * side_ + iu * side_ + iv);
}

Vec3f TranslationVotes::BinDirection(std::uint16_t bin) const {
  const std::int32_t b = bin;
  const std::int32_t face_cells = side_ * side_;
  if (b >= 3 * face_cells) return Vec3f::Zero();  // the skip bin
  const std::int32_t face = b / face_cells;
  const std::int32_t iu = (b % face_cells) / side_;
  const std::int32_t iv = b % side_;
  const float s = static_cast<float>(side_);
  // Cell centre in warped coordinates, then u = tan(u'·π/4).
  const float u = std::tan((2.0f * (static_cast<float>(iu) + 0.5f) / s - 1.0f) *
                           0.25f * Constants<float>::kPi);
  const float v = std::tan((2.0f * (static_cast<float>(iv) + 0.5f) / s - 1.0f) *
                           0.25f * Constants<float>::kPi);
  Vec3f t;
  if (face == 0) {
    t = Vec3f(1.0f, u, v);
  } else if (face == 1) {
    t = Vec3f(u, 1.0f, v);
  } else {
    t = Vec3f(u, v, 1.0f);
  }
  return t.normalized();
}

}  // namespace rbslam::mono
