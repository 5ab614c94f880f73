// Equal cuts of the elements of a list of arrays taken end to end, for the
// elementwise passes of an update (Adam's step, the Polyak average) that two
// threads share piece by piece. Each element is computed alone, so a pass
// gives the same bits however it is cut.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace lnt {

// The pieces a pass over `total` elements is cut into: none under 16,384 elements, at most 16.
inline int64_t element_pieces(int64_t total) { return std::clamp<int64_t>(total / 16384, 1, 16); }

// For piece `piece` of `pieces` of the `count` arrays of sizes size_of(i) end to end: f(i, begin, end)
// for each array it overlaps, [begin, end) counted within that array. The cuts fall on multiples of 16
// elements (whole vector registers), the last piece ends at `total`.
template <class SizeOf, class F>
void for_piece_spans(size_t count, SizeOf size_of, int64_t total, int64_t piece, int64_t pieces, F f) {
  auto cut = [&](int64_t p) { return p >= pieces ? total : (total * p / pieces) / 16 * 16; };
  const int64_t low = cut(piece), high = cut(piece + 1);
  int64_t offset = 0;
  for (size_t i = 0; i < count && offset < high; ++i) {
    const int64_t n = size_of(i);
    const int64_t begin = std::max(low, offset), end = std::min(high, offset + n);
    if (begin < end) f(i, begin - offset, end - offset);
    offset += n;
  }
}

}  // namespace lnt
