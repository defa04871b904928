#pragma once
// The search's memory: a fixed pool of labels with an open-addressing index
// by bin key, a binary heap of the open labels, and a free list. One label
// slot beyond the capacity holds the goal (kGoal), which is never hashed and
// never evicted.
//
// Heap order (a strict total order, so the search is deterministic): f in
// whole metres, then the smaller excess (the horizontal detour the climb
// limit still demands), then the larger g, then the index. Climb- and
// descent-limited missions have a plateau of equal f (every segment at the
// climb limit keeps g + h constant); the tie-breaks follow the label nearest
// to arriving at the goal's altitude at the goal, deepest first, instead of
// widening every climb at once.
//
// Memory: MaxLabels x (36 B label + 2 B heap + 2 B free list + 1 bit mark)
// plus a hash of 16-bit slots at most 2/3 full. Cost: find/insert/erase O(1) expected
// (linear probing, backward-shift deletion, every probe loop bounded by the
// table size); push/pop/decrease O(log n) (sifts bounded at 32 levels);
// evict_quarter and reweight O(open labels).
#include <array>
#include <cstddef>
#include <cstdint>

namespace planner {

struct SearchLabel {
  float x = 0.0F;
  float y = 0.0F;
  float z = 0.0F;
  float g = 0.0F;       // 3-D length from the start
  float f = 0.0F;       // g + weight * h
  float slack = 0.0F;   // z - floor at (x, y), or a lower bound of it
  float excess = 0.0F;  // horizontal detour still needed to reach the goal's altitude (m)
  std::uint32_t key = 0;
  std::uint16_t parent = 0;
  std::uint16_t state = 0;  // heap position, or kClosed / kFreed
};

template <std::size_t MaxLabels>
class LabelStore {
  static_assert(MaxLabels >= 64 && MaxLabels <= 16000, "label capacity must be 64..16000");

 public:
  static constexpr std::uint16_t kNone = 0xFFFF;
  static constexpr auto kGoal = static_cast<std::uint16_t>(MaxLabels);
  static constexpr std::uint16_t kClosed = 0xFFFF;
  static constexpr std::uint16_t kFreed = 0xFFFE;

  constexpr LabelStore() noexcept = default;

  // Empties the store; at most `cap` labels (64..MaxLabels) will be used.
  // Cost O(hash size).
  void reset(std::size_t cap) noexcept {
    cap_ = cap < 64 ? 64 : (cap > MaxLabels ? MaxLabels : cap);
    for (std::size_t i = 0; i < kHashSize; ++i) {
      hash_[i] = 0;
    }
    used_ = 0;
    free_count_ = 0;
    heap_size_ = 0;
    labels_[kGoal] = SearchLabel{};
    labels_[kGoal].state = kFreed;
  }
  [[nodiscard]] static constexpr std::size_t hash_size() noexcept { return kHashSize; }

  SearchLabel& operator[](std::uint16_t i) noexcept { return labels_[i]; }
  const SearchLabel& operator[](std::uint16_t i) const noexcept { return labels_[i]; }

  // ---- slots
  // A free slot, or kNone when `cap` slots hold labels.
  std::uint16_t alloc() noexcept {
    if (free_count_ > 0) {
      return free_[--free_count_];
    }
    if (used_ < cap_) {
      return static_cast<std::uint16_t>(used_++);
    }
    return kNone;
  }
  void release(std::uint16_t i) noexcept {
    labels_[i].state = kFreed;
    free_[free_count_++] = i;
  }
  [[nodiscard]] std::size_t slots_used() const noexcept { return used_; }
  [[nodiscard]] std::size_t capacity() const noexcept { return cap_; }
  [[nodiscard]] std::size_t in_use() const noexcept { return used_ - free_count_; }

  // ---- index by bin key
  // Label index of `key`, or kNone.
  [[nodiscard]] std::uint16_t find(std::uint32_t key) const noexcept {
    std::size_t s = slot(key);
    for (std::size_t guard = 0; guard < kHashSize; ++guard) {
      const std::uint16_t e = hash_[s];
      if (e == 0) {
        return kNone;
      }
      if (labels_[e - 1].key == key) {
        return static_cast<std::uint16_t>(e - 1);
      }
      s = (s + 1) & (kHashSize - 1);
    }
    return kNone;
  }
  void insert(std::uint32_t key, std::uint16_t idx) noexcept {
    std::size_t s = slot(key);
    for (std::size_t guard = 0; guard < kHashSize; ++guard) {
      if (hash_[s] == 0) {
        hash_[s] = static_cast<std::uint16_t>(idx + 1);
        return;
      }
      s = (s + 1) & (kHashSize - 1);
    }
  }
  // Linear-probing deletion with backward shift (no tombstones).
  void erase(std::uint32_t key) noexcept {
    std::size_t s = slot(key);
    std::size_t guard = 0;
    for (; guard < kHashSize; ++guard) {
      const std::uint16_t e = hash_[s];
      if (e == 0) {
        return;
      }
      if (labels_[e - 1].key == key) {
        break;
      }
      s = (s + 1) & (kHashSize - 1);
    }
    if (guard == kHashSize) {
      return;
    }
    std::size_t hole = s;
    std::size_t j = s;
    for (std::size_t g2 = 0; g2 < kHashSize; ++g2) {
      j = (j + 1) & (kHashSize - 1);
      const std::uint16_t e = hash_[j];
      if (e == 0) {
        break;
      }
      const std::size_t home = slot(labels_[e - 1].key);
      // Move e into the hole unless its home lies cyclically in (hole, j].
      const bool stays = hole <= j ? (home > hole && home <= j) : (home > hole || home <= j);
      if (!stays) {
        hash_[hole] = e;
        hole = j;
      }
    }
    hash_[hole] = 0;
  }

  // ---- heap of open labels
  [[nodiscard]] bool empty() const noexcept { return heap_size_ == 0; }
  [[nodiscard]] std::size_t open_count() const noexcept { return heap_size_; }
  [[nodiscard]] bool is_open(std::uint16_t i) const noexcept {
    return labels_[i].state != kClosed && labels_[i].state != kFreed;
  }
  void push(std::uint16_t i) noexcept {
    heap_[heap_size_] = i;
    ++heap_size_;
    sift_up(heap_size_ - 1);
  }
  // Removes and returns the first open label (the store must not be empty).
  std::uint16_t pop() noexcept {
    const std::uint16_t top = heap_[0];
    --heap_size_;
    if (heap_size_ > 0) {
      heap_[0] = heap_[heap_size_];
      labels_[heap_[0]].state = 0;
      sift_down(0);
    }
    labels_[top].state = kClosed;
    return top;
  }
  // After an open label's key got smaller (f, or a tie-break).
  void decreased(std::uint16_t i) noexcept { sift_up(labels_[i].state); }

  // f = g + w_new h for every open label, from h = (f - g) / w_old; the heap
  // is rebuilt. O(open labels).
  void reweight(double w_old, double w_new) noexcept {
    for (std::size_t k = 0; k < heap_size_; ++k) {
      SearchLabel& l = labels_[heap_[k]];
      const double h = (static_cast<double>(l.f) - static_cast<double>(l.g)) / w_old;
      l.f = static_cast<float>(static_cast<double>(l.g) + w_new * h);
    }
    heapify();
  }

  // Frees the closed labels no open label descends from (dead branches of
  // the search tree): they are no one's parent any more, so only their bins'
  // memory of having been expanded is lost (a later push there opens the bin
  // again). The root (the start), `live` (the label being expanded) with its
  // ancestry, and the goal's ancestry are kept. Returns the
  // number freed. Cost O(slots + open labels x depth), parent walks bounded by
  // the capacity.
  std::size_t collect(std::uint16_t root, std::uint16_t live = kNone) noexcept {
    for (auto& m : mark_) {
      m = 0;
    }
    auto mark = [&](std::uint16_t i) { mark_[i >> 3U] = static_cast<std::uint8_t>(mark_[i >> 3U] | (1U << (i & 7U))); };
    auto marked = [&](std::uint16_t i) { return (mark_[i >> 3U] & (1U << (i & 7U))) != 0U; };
    if (root < MaxLabels) {  // (kNone is above every index)
      mark(root);
    }
    for (std::size_t k = 0; k <= heap_size_; ++k) {
      // The open labels' ancestry, then (k == heap_size_) `live` and its own.
      std::uint16_t c = k < heap_size_ ? labels_[heap_[k]].parent : live;
      for (std::size_t guard = 0; guard < MaxLabels && c != kNone && c < MaxLabels && !marked(c); ++guard) {
        mark(c);
        c = labels_[c].parent;
      }
    }
    std::size_t freed = 0;
    for (std::size_t i = 0; i < used_; ++i) {
      const auto idx = static_cast<std::uint16_t>(i);
      if (labels_[idx].state == kClosed && !marked(idx)) {
        erase(labels_[idx].key);
        release(idx);
        ++freed;
      }
    }
    return freed;
  }

  // Evicts the open labels (never the goal) in the top f bins until about a
  // quarter of the capacity is free; `cut_f` is the f from which labels were
  // dropped. Returns the number evicted (0: nothing evictable). O(open labels).
  std::size_t evict_quarter(float& cut_f) noexcept {
    if (heap_size_ == 0) {
      return 0;
    }
    float lo = labels_[heap_[0]].f;
    float hi = lo;
    for (std::size_t k = 0; k < heap_size_; ++k) {
      const float f = labels_[heap_[k]].f;
      hi = f > hi ? f : hi;
    }
    constexpr std::size_t kBins = 32;
    std::array<std::uint16_t, kBins> count{};
    const float span = hi - lo;
    auto bin = [&](float f) {
      if (!(span > 0.0F)) {
        return kBins - 1;
      }
      const auto b = static_cast<std::size_t>((f - lo) / span * static_cast<float>(kBins - 1));
      return b < kBins ? b : kBins - 1;
    };
    for (std::size_t k = 0; k < heap_size_; ++k) {
      if (heap_[k] != kGoal) {
        ++count[bin(labels_[heap_[k]].f)];
      }
    }
    const std::size_t want = cap_ / 4;
    std::size_t take = 0;
    std::size_t cut = kBins;
    while (cut > 1 && take < want) {
      --cut;
      take += count[cut];
    }
    if (take == 0) {
      return 0;
    }
    cut_f = lo + span * static_cast<float>(cut) / static_cast<float>(kBins - 1);
    std::size_t keep = 0;
    std::size_t evicted = 0;
    for (std::size_t k = 0; k < heap_size_; ++k) {
      const std::uint16_t i = heap_[k];
      if (i != kGoal && bin(labels_[i].f) >= cut) {
        erase(labels_[i].key);
        release(i);
        ++evicted;
      } else {
        heap_[keep++] = i;
      }
    }
    heap_size_ = keep;
    heapify();
    return evicted;
  }

 private:
  static constexpr std::size_t hash_size_for(std::size_t n) noexcept {
    std::size_t s = 64;
    while (2 * s < 3 * n) {  // load <= 2/3
      s *= 2;
    }
    return s;
  }
  static constexpr std::size_t kHashSize = hash_size_for(MaxLabels);
  static constexpr float kTieInv = 1.0F;  // 1 / (f resolution of the heap order, m)

  static std::size_t slot(std::uint32_t key) noexcept {
    return static_cast<std::size_t>((key * 0x9E3779B1U) >> 7U) & (kHashSize - 1);
  }

  bool less(std::uint16_t a, std::uint16_t b) const noexcept {
    const SearchLabel& la = labels_[a];
    const SearchLabel& lb = labels_[b];
    // f > 0, so truncation is the floor.
    const auto fa = static_cast<std::uint32_t>(la.f * kTieInv);
    const auto fb = static_cast<std::uint32_t>(lb.f * kTieInv);
    if (fa != fb) {
      return fa < fb;
    }
    if (la.excess != lb.excess) {
      return la.excess < lb.excess;
    }
    return la.g > lb.g || (la.g == lb.g && a < b);
  }
  // Heap slot k holds label v; the label's state records the slot.
  void put(std::size_t k, std::uint16_t v) noexcept {
    heap_[k] = v;
    labels_[v].state = static_cast<std::uint16_t>(k);
  }
  void sift_up(std::size_t k) noexcept {
    const std::uint16_t v = heap_[k];
    for (std::size_t guard = 0; guard < 32 && k > 0; ++guard) {
      const std::size_t p = (k - 1) / 2;
      if (!less(v, heap_[p])) {
        break;
      }
      put(k, heap_[p]);
      k = p;
    }
    put(k, v);
  }
  void sift_down(std::size_t k) noexcept {
    const std::uint16_t v = heap_[k];
    for (std::size_t guard = 0; guard < 32; ++guard) {
      const std::size_t l = 2 * k + 1;
      if (l >= heap_size_) {
        break;
      }
      std::size_t m = l;
      if (l + 1 < heap_size_ && less(heap_[l + 1], heap_[l])) {
        m = l + 1;
      }
      if (!less(heap_[m], v)) {
        break;
      }
      put(k, heap_[m]);
      k = m;
    }
    put(k, v);
  }
  void heapify() noexcept {
    for (std::size_t k = 0; k < heap_size_; ++k) {
      labels_[heap_[k]].state = static_cast<std::uint16_t>(k);
    }
    for (std::size_t k = heap_size_ / 2 + 1; k-- > 0;) {
      if (k < heap_size_) {
        sift_down(k);
      }
    }
  }

  std::size_t cap_ = 0;
  std::size_t used_ = 0;
  std::size_t free_count_ = 0;
  std::size_t heap_size_ = 0;
  std::array<SearchLabel, MaxLabels + 1> labels_{};
  std::array<std::uint16_t, kHashSize> hash_{};
  std::array<std::uint16_t, MaxLabels + 1> heap_{};
  std::array<std::uint16_t, MaxLabels> free_{};
  std::array<std::uint8_t, (MaxLabels + 8) / 8> mark_{};  // collect()'s marks
};

}  // namespace planner
