// The front of an invasion: a set of throat ranks with pop-minimum.
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

namespace tetrapore {

// The non-wetting front as a set of throat ranks (rank = position in the
// (Pe, throat id) order): a 64-ary tree of bitmaps. Each throat enters the
// front at most once, so a set suffices; push and pop-min cost O(log64 T)
// word operations on a structure of T/8 bytes that stays in cache, instead of
// the cache misses of a binary heap of (Pe, id) entries.
template <class I>
class RankFront {
 public:
  explicit RankFront(std::size_t n) {
    std::size_t words = std::max<std::size_t>(1, (n + 63) / 64);
    for (;;) {
      level_.emplace_back(words, 0);
      if (words == 1) break;
      words = (words + 63) / 64;
    }
  }
  bool empty() const { return level_.back()[0] == 0; }
  void push(I r) {
    std::size_t i = static_cast<std::size_t>(r);
    for (auto& lv : level_) {
      std::uint64_t& w = lv[i >> 6];
      const bool was_empty = w == 0;
      w |= std::uint64_t{1} << (i & 63);
      if (!was_empty) return;
      i >>= 6;
    }
  }
  /// Removes r if it is there (nothing otherwise).
  void erase(I r) {
    std::size_t i = static_cast<std::size_t>(r);
    for (auto& lv : level_) {
      std::uint64_t& w = lv[i >> 6];
      const std::uint64_t bit = std::uint64_t{1} << (i & 63);
      if (!(w & bit)) return;
      w &= ~bit;
      if (w != 0) return;
      i >>= 6;
    }
  }
  I top() const {
    std::size_t i = 0;
    for (std::size_t l = level_.size(); l-- > 0;)
      i = (i << 6) + static_cast<std::size_t>(__builtin_ctzll(level_[l][i]));
    return static_cast<I>(i);
  }
  I pop() {
    std::size_t i = 0;
    for (std::size_t l = level_.size(); l-- > 0;)
      i = (i << 6) + static_cast<std::size_t>(__builtin_ctzll(level_[l][i]));
    const I r = static_cast<I>(i);
    for (auto& lv : level_) {
      std::uint64_t& w = lv[i >> 6];
      w &= ~(std::uint64_t{1} << (i & 63));
      if (w != 0) break;
      i >>= 6;
    }
    return r;
  }

 private:
  std::vector<std::vector<std::uint64_t>> level_;  // leaves first
};

}  // namespace tetrapore
