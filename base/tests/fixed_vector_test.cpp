// uav::FixedVector against a second implementation: std::vector with the
// capacity rule applied by the test, driven by the same random operations.
// After every step both must hold the same elements and agree on the status;
// the operations under test must not allocate (the std::vector oracle may,
// so it runs outside the probe's scope).
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <new>
#include <vector>

#include "alloc_probe.hpp"
#include "base/fixed_vector.hpp"

namespace {

using uav::FixedStatus;
using uav::FixedVector;

struct Item {
  std::int32_t a = 0;
  double b = 0.0;
  bool operator==(const Item&) const = default;
};

constexpr std::size_t kN = 7;

// The oracle: what each operation must do, written with std::vector.
FixedStatus model_push(std::vector<Item>& m, const Item& v) {
  if (m.size() >= kN) {
    return FixedStatus::kFull;
  }
  m.push_back(v);
  return FixedStatus::kOk;
}
FixedStatus model_insert(std::vector<Item>& m, std::size_t i, const Item& v) {
  if (i > m.size()) {
    return FixedStatus::kOutOfRange;
  }
  if (m.size() >= kN) {
    return FixedStatus::kFull;
  }
  m.insert(m.begin() + static_cast<std::ptrdiff_t>(i), v);
  return FixedStatus::kOk;
}
FixedStatus model_erase(std::vector<Item>& m, std::size_t i) {
  if (i >= m.size()) {
    return FixedStatus::kOutOfRange;
  }
  m.erase(m.begin() + static_cast<std::ptrdiff_t>(i));
  return FixedStatus::kOk;
}

std::uint64_t next(std::uint64_t& x) {  // xorshift64
  x ^= x << 13U;
  x ^= x >> 7U;
  x ^= x << 17U;
  return x;
}

TEST(FixedVector, MatchesAStdVectorModelUnderRandomOperations) {
  FixedVector<Item, kN> v;
  std::vector<Item> model;
  model.reserve(kN + 1U);
  std::uint64_t x = 0x1234567ULL;
  int full_seen = 0;
  int out_of_range_seen = 0;
  for (int step = 0; step < 100000; ++step) {
    const std::uint64_t r = next(x);
    const Item item{static_cast<std::int32_t>(r % 1000U), static_cast<double>(r % 77U) * 0.5};
    const std::size_t i = static_cast<std::size_t>((r >> 20U) % (kN + 2U));  // past the end too
    FixedStatus got = FixedStatus::kOk;
    FixedStatus want = FixedStatus::kOk;
    alloc_probe::Counts used{};
    {
      alloc_probe::Scope scope;
      switch (r % 5U) {
        case 0:
        case 1: got = v.push_back(item); break;
        case 2: got = v.insert(i, item); break;
        case 3: got = v.erase(i); break;
        default: got = (r & 0x100U) != 0U ? v.pop_back() : (v.clear(), FixedStatus::kOk); break;
      }
      used = scope.counts();
    }
    switch (r % 5U) {
      case 0:
      case 1: want = model_push(model, item); break;
      case 2: want = model_insert(model, i, item); break;
      case 3: want = model_erase(model, i); break;
      default:
        if ((r & 0x100U) != 0U) {
          want = model.empty() ? FixedStatus::kOutOfRange : FixedStatus::kOk;
          if (!model.empty()) {
            model.pop_back();
          }
        } else {
          model.clear();
        }
        break;
    }
    ASSERT_EQ(used.total(), 0U) << "step " << step;
    ASSERT_EQ(got, want) << "step " << step << " op " << r % 5U << " i " << i;
    full_seen += got == FixedStatus::kFull ? 1 : 0;
    out_of_range_seen += got == FixedStatus::kOutOfRange ? 1 : 0;
    ASSERT_EQ(v.size(), model.size());
    ASSERT_EQ(v.full(), model.size() == kN);
    for (std::size_t k = 0; k < model.size(); ++k) {
      ASSERT_EQ(v[k], model[k]) << "step " << step << " index " << k;
      ASSERT_EQ(v.get(k), &v[k]);
    }
    ASSERT_EQ(v.get(model.size()), nullptr);
    ASSERT_EQ(v.span().size(), model.size());
    ASSERT_EQ(static_cast<std::size_t>(v.end() - v.begin()), model.size());
  }
  // The random walk reached both statuses many times (the test is not vacuous).
  EXPECT_GT(full_seen, 1000);
  EXPECT_GT(out_of_range_seen, 1000);
}

TEST(FixedVector, RemovedSlotsReadAsDefaultAndZeroInitialisedStorageStaysZero) {
  // A removed or cleared slot is reset, so a copied or compared object holds
  // no stale data beyond size().
  FixedVector<Item, 3> v;
  ASSERT_EQ(v.push_back({1, 1.0}), FixedStatus::kOk);
  ASSERT_EQ(v.push_back({2, 2.0}), FixedStatus::kOk);
  ASSERT_EQ(v.erase(0), FixedStatus::kOk);
  const Item* raw = v.begin();
  EXPECT_EQ(raw[0], (Item{2, 2.0}));
  EXPECT_EQ(raw[1], Item{});
  v.clear();
  EXPECT_EQ(raw[0], Item{});

  // All-zero bytes are a valid empty vector (objects in .bss).
  alignas(FixedVector<Item, 3>) unsigned char zeros[sizeof(FixedVector<Item, 3>)] = {};
  auto* z = new (zeros) FixedVector<Item, 3>;  // placement: no heap
  EXPECT_TRUE(z->empty());
  for (unsigned char c : zeros) {
    EXPECT_EQ(c, 0U);
  }
  std::destroy_at(z);
}

constexpr int constexpr_sum() {
  FixedVector<int, 4> v;
  for (int k = 1; k <= 6; ++k) {
    (void)v.push_back(k);  // 5 and 6 are refused: full
  }
  (void)v.erase(1);
  int s = 0;
  for (int e : v) {
    s += e;
  }
  return s;
}
static_assert(constexpr_sum() == 1 + 3 + 4, "usable in constant expressions");
static_assert(FixedVector<int, 4>::capacity() == 4);

}  // namespace
