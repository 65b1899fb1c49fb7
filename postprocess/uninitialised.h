// std::vector storage whose new elements are not zeroed, for arrays that threads fill anyway.
#pragma once

#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace sinter {

// std::allocator, but resize() leaves new elements of trivial types uninitialised: their memory is first
// touched by whoever fills them (fresh pages cost more than filling them).
template <class T> struct UninitialisedAllocator : std::allocator<T> {
  template <class U> struct rebind { using other = UninitialisedAllocator<U>; };
  UninitialisedAllocator() = default;
  template <class U> UninitialisedAllocator(const UninitialisedAllocator<U> &) noexcept {}
  template <class U> void construct(U *p) noexcept { ::new (static_cast<void *>(p)) U; }
  template <class U, class... Args> void construct(U *p, Args &&...args) {
    ::new (static_cast<void *>(p)) U(std::forward<Args>(args)...);
  }
};
template <class T> using UninitialisedVector = std::vector<T, UninitialisedAllocator<T>>;

} // namespace sinter
