#pragma once
// uav::FixedVector<T, N>: a sequence of at most N elements stored inline (no
// heap, ever), for the array-plus-count pairs of flight code. Capacity is a
// template argument; running out of it is the named status kFull, never a
// write past the storage.
//
// The storage is a std::array<T, N> value-initialised at construction, so a
// FixedVector in a zero-initialised object (.bss) stays all-zero and the
// type is usable in constexpr code. T must be default-constructible and
// copy-assignable (the flight code's plain aggregates are).
//
// Element access by index has the precondition i < size(), like std::array;
// get(i) is the checked form (nullptr when out of range).
//
// Cost: push_back, pop_back, clear, operator[] O(1); erase(i) and insert(i)
// O(size() - i) element copies; nothing allocates.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

namespace uav {

enum class FixedStatus : std::uint8_t {
  kOk,
  kFull,        // the vector holds N elements already
  kOutOfRange,  // an index at or past size()
};

[[nodiscard]] constexpr const char* to_string(FixedStatus s) noexcept {
  switch (s) {
    case FixedStatus::kOk: return "ok";
    case FixedStatus::kFull: return "full";
    case FixedStatus::kOutOfRange: return "out_of_range";
  }
  return "unknown";
}

template <typename T, std::size_t N>
class FixedVector {
  static_assert(N >= 1, "a FixedVector holds at least one element");
  static_assert(std::is_default_constructible_v<T> && std::is_copy_assignable_v<T>,
                "elements are stored in a std::array and copied in");

 public:
  using value_type = T;
  static constexpr std::size_t kCapacity = N;

  [[nodiscard]] constexpr std::size_t size() const noexcept { return size_; }
  [[nodiscard]] static constexpr std::size_t capacity() noexcept { return N; }
  [[nodiscard]] constexpr bool empty() const noexcept { return size_ == 0U; }
  [[nodiscard]] constexpr bool full() const noexcept { return size_ == N; }

  [[nodiscard]] constexpr FixedStatus push_back(const T& v) noexcept {
    if (size_ >= N) {
      return FixedStatus::kFull;
    }
    items_[size_++] = v;
    return FixedStatus::kOk;
  }

  // Inserts v before position i (i == size() appends); later elements move up one.
  [[nodiscard]] constexpr FixedStatus insert(std::size_t i, const T& v) noexcept {
    if (i > size_) {
      return FixedStatus::kOutOfRange;
    }
    if (size_ >= N) {
      return FixedStatus::kFull;
    }
    for (std::size_t k = size_; k > i; --k) {
      items_[k] = items_[k - 1U];
    }
    items_[i] = v;
    ++size_;
    return FixedStatus::kOk;
  }

  // Removes element i; later elements move down one place (order kept).
  constexpr FixedStatus erase(std::size_t i) noexcept {
    if (i >= size_) {
      return FixedStatus::kOutOfRange;
    }
    for (std::size_t k = i; k + 1U < size_; ++k) {
      items_[k] = items_[k + 1U];
    }
    --size_;
    items_[size_] = T{};  // a removed slot reads as a default element again
    return FixedStatus::kOk;
  }

  constexpr FixedStatus pop_back() noexcept {
    return size_ == 0U ? FixedStatus::kOutOfRange : erase(size_ - 1U);
  }

  constexpr void clear() noexcept {
    for (std::size_t k = 0; k < size_; ++k) {
      items_[k] = T{};
    }
    size_ = 0;
  }

  // Precondition i < size().
  [[nodiscard]] constexpr T& operator[](std::size_t i) noexcept { return items_[i]; }
  [[nodiscard]] constexpr const T& operator[](std::size_t i) const noexcept { return items_[i]; }
  [[nodiscard]] constexpr T* get(std::size_t i) noexcept { return i < size_ ? &items_[i] : nullptr; }
  [[nodiscard]] constexpr const T* get(std::size_t i) const noexcept { return i < size_ ? &items_[i] : nullptr; }

  [[nodiscard]] constexpr T* begin() noexcept { return items_.data(); }
  [[nodiscard]] constexpr T* end() noexcept { return items_.data() + size_; }
  [[nodiscard]] constexpr const T* begin() const noexcept { return items_.data(); }
  [[nodiscard]] constexpr const T* end() const noexcept { return items_.data() + size_; }
  [[nodiscard]] constexpr std::span<T> span() noexcept { return {items_.data(), size_}; }
  [[nodiscard]] constexpr std::span<const T> span() const noexcept { return {items_.data(), size_}; }

 private:
  std::array<T, N> items_{};
  std::size_t size_ = 0;
};

}  // namespace uav
