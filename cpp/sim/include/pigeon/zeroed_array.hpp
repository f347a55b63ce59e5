// A fixed-size array that starts as zeros, taken from calloc. A large one is mapped from pages the
// kernel hands out zeroed, so none is written at construction and a page takes memory only when a
// value on it is first changed: a dense per-link table of which a range-limited swarm touches a
// narrow band costs that band, not the whole table.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <type_traits>

namespace pigeon {

template <typename Value>
class ZeroedArray {
  static_assert(std::is_trivially_copyable<Value>::value && std::is_arithmetic<Value>::value,
                "all-zero bytes must be the value zero");

 public:
  ZeroedArray() = default;
  // Throws std::bad_alloc when the memory cannot be had.
  explicit ZeroedArray(std::size_t size)
      : values_(static_cast<Value*>(std::calloc(size == 0 ? 1 : size, sizeof(Value)))), size_(size) {
    if (values_ == nullptr) throw std::bad_alloc();
  }

  Value& operator[](std::size_t index) noexcept { return values_.get()[index]; }
  const Value& operator[](std::size_t index) const noexcept { return values_.get()[index]; }
  std::size_t size() const noexcept { return size_; }

 private:
  struct Free {
    void operator()(Value* values) const noexcept { std::free(values); }
  };
  std::unique_ptr<Value, Free> values_;
  std::size_t size_ = 0;
};

}  // namespace pigeon
