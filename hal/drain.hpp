#pragma once
// Hands what a backend has queued under its lock to the caller's buffer.
#include <iterator>
#include <vector>

namespace adea::hal {

// Moves every element of `from` to the end of `out` and leaves `from` empty. When `out` is empty
// (the usual case: callers clear their buffer first) the two just swap storage.
template <class T> void drain(std::vector<T>& from, std::vector<T>& out) {
  if (out.empty()) {
    out.swap(from);
    return;
  }
  out.insert(out.end(), std::make_move_iterator(from.begin()), std::make_move_iterator(from.end()));
  from.clear();
}

} // namespace adea::hal
