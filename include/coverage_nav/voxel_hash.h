// Open-addressing hash of integer voxel keys, reused between clouds (no allocation once
// warm). It backs the VoxelGrid, the 2-D de-duplication and the unorganized outlier test,
// where std::unordered_map or a sort of all keys costs more than the whole latency budget.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace coverage_nav {

class VoxelHash {
 public:
  static constexpr uint64_t kEmpty = ~0ull;

  /// Packs a voxel's integer coordinates (each within +-2^20) into one key.
  static uint64_t key(int ix, int iy, int iz) {
    constexpr int64_t off = 1 << 20;
    return (static_cast<uint64_t>(ix + off) << 42) | (static_cast<uint64_t>(iy + off) << 21) |
           static_cast<uint64_t>(iz + off);
  }
  static uint64_t key(float x, float y, float z, float inv_size) {
    return key(cell(x * inv_size), cell(y * inv_size), cell(z * inv_size));
  }
  /// Cell index of a scaled coordinate, clamped to the key's range (far points share the
  /// border cells instead of overflowing; NaN goes to the lowest cell).
  static int cell(float v) {
    constexpr float lim = float((1 << 20) - 1);
    return static_cast<int>(std::floor(v >= -lim ? (v <= lim ? v : lim) : -lim));
  }

  /// Empties the table, sized for up to n distinct keys (load factor <= 0.5).
  void reset(std::size_t n) {
    std::size_t cap = 64;
    while (cap < 2 * n) cap <<= 1;
    if (keys_.size() != cap) {
      keys_.assign(cap, kEmpty);
      values_.assign(cap, 0);
    } else {
      std::fill(keys_.begin(), keys_.end(), kEmpty);
    }
    mask_ = cap - 1;
  }

  /// The slot of key k, inserting it (value 0) when new; `inserted` says which.
  std::size_t slot(uint64_t k, bool& inserted) {
    std::size_t i = mix(k) & mask_;
    while (keys_[i] != kEmpty && keys_[i] != k) i = (i + 1) & mask_;
    inserted = keys_[i] == kEmpty;
    if (inserted) {
      keys_[i] = k;
      values_[i] = 0;
    }
    return i;
  }

  /// The value stored for k, or `missing` when k is absent.
  uint32_t find(uint64_t k, uint32_t missing) const {
    std::size_t i = mix(k) & mask_;
    while (keys_[i] != kEmpty) {
      if (keys_[i] == k) return values_[i];
      i = (i + 1) & mask_;
    }
    return missing;
  }

  uint32_t& value(std::size_t slot) { return values_[slot]; }

 private:
  static std::size_t mix(uint64_t k) {  // splitmix64 finaliser: voxel keys are very regular
    k ^= k >> 31;
    k *= 0x7fb5d329728ea185ull;
    k ^= k >> 27;
    k *= 0x81dadef4bc2dd44dull;
    k ^= k >> 33;
    return static_cast<std::size_t>(k);
  }

  std::vector<uint64_t> keys_;
  std::vector<uint32_t> values_;
  std::size_t mask_ = 0;
};

}  // namespace coverage_nav
