// Lock-free hand-over of the latest value of a trivially copyable struct from one writer thread
// (the LCM receive thread) to reader threads (the loops): the writer never waits; a reader that
// overlapped a write copies again. The payload lives in atomic words, so there is no data race.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace pigeon {

template <typename Value>
class Seqlock {
  static_assert(std::is_trivially_copyable<Value>::value, "Seqlock holds trivially copyable values only");

 public:
  Seqlock() noexcept {
    for (auto& word : words_) word.store(0, std::memory_order_relaxed);
  }
  Seqlock(const Seqlock&) = delete;
  Seqlock& operator=(const Seqlock&) = delete;

  // Single writer only.
  void store(const Value& value) noexcept {
    const std::uint64_t sequence = sequence_.load(std::memory_order_relaxed);
    sequence_.store(sequence + 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    const unsigned char* bytes = reinterpret_cast<const unsigned char*>(&value);
    for (std::size_t index = 0; index < kWords; ++index) {
      std::uint64_t word = 0;
      const std::size_t offset = index * sizeof(std::uint64_t);
      const std::size_t length = sizeof(Value) - offset < sizeof(word) ? sizeof(Value) - offset : sizeof(word);
      std::memcpy(&word, bytes + offset, length);
      words_[index].store(word, std::memory_order_relaxed);
    }
    sequence_.store(sequence + 2, std::memory_order_release);
  }

  // Copies the latest value into *out. False when nothing was ever stored, or when every one of
  // max_attempts copies overlapped a write (then *out is unchanged): a reader must then go on with
  // the copy it has. Retrying longer does not help when the reader has preempted the writer on
  // its CPU (a real-time loop over a receive thread): the write cannot finish until the reader yields.
  bool load(Value* out, int max_attempts = 8) const noexcept {
    for (int attempt = 0; attempt < max_attempts; ++attempt) {
      const std::uint64_t before = sequence_.load(std::memory_order_acquire);
      if (before == 0) return false;
      if ((before & 1U) != 0) continue;
      Value copy;
      unsigned char* bytes = reinterpret_cast<unsigned char*>(&copy);
      for (std::size_t index = 0; index < kWords; ++index) {
        const std::uint64_t word = words_[index].load(std::memory_order_relaxed);
        const std::size_t offset = index * sizeof(std::uint64_t);
        const std::size_t length = sizeof(Value) - offset < sizeof(word) ? sizeof(Value) - offset : sizeof(word);
        std::memcpy(bytes + offset, &word, length);
      }
      std::atomic_thread_fence(std::memory_order_acquire);
      if (sequence_.load(std::memory_order_relaxed) == before) {
        *out = copy;
        return true;
      }
    }
    return false;
  }

  // How many values were stored so far.
  std::uint64_t store_count() const noexcept { return sequence_.load(std::memory_order_acquire) / 2; }

 private:
  static constexpr std::size_t kWords = (sizeof(Value) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);
  std::atomic<std::uint64_t> sequence_{0};
  std::atomic<std::uint64_t> words_[kWords];
};

}  // namespace pigeon
