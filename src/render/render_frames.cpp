// Frames drawn by several renderers at once, handed on in frame order: llvmpipe leaves part of
// each core idle while one context clears, resolves and reads back, so two contexts keep both
// cores busy. Each frame is drawn alone by one renderer, so the bytes do not depend on how many.
#include <algorithm>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "wirewave/render.h"

namespace wirewave {

namespace {
// one worker's hand-over place: the frame it drew last, until the caller has taken it
struct Slot {
  std::mutex m;
  std::condition_variable cv;
  std::vector<std::uint8_t> pixels;
  bool full = false;
  std::exception_ptr error;
};
}  // namespace

int frame_workers() { return static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 4u)); }

void render_frames(int width, int height, std::size_t count, int workers,
                   const std::function<DrawList(std::size_t)>& build,
                   const std::function<void(std::size_t, const std::vector<std::uint8_t>&)>& consume) {
  if (count == 0) return;
  const auto n = static_cast<std::size_t>(
      std::clamp<std::size_t>(static_cast<std::size_t>(std::max(1, workers)), 1, std::max<std::size_t>(1, count)));
  std::vector<Slot> slots(n);
  std::mutex stop_m;
  bool stop = false;
  auto stopped = [&] {
    std::lock_guard<std::mutex> g(stop_m);
    return stop;
  };
  // worker w draws frames w, w + n, ... in its own GL context (made current in its thread)
  auto work = [&](std::size_t w) {
    Slot& s = slots[w];
    try {
      FrameRenderer renderer(width, height);
      for (std::size_t k = w; k < count && !stopped(); k += n) {
        const std::vector<std::uint8_t>& px = renderer.render(build(k));
        std::unique_lock<std::mutex> lock(s.m);
        s.cv.wait(lock, [&] { return !s.full || stopped(); });
        if (stopped()) return;
        s.pixels = px;
        s.full = true;
        s.cv.notify_all();
      }
    } catch (...) {
      // the error first, then the stop, then every slot woken: the other workers stop after the
      // frame in hand, and the caller, whichever slot it waits on, finds the error
      {
        std::lock_guard<std::mutex> lock(s.m);
        s.error = std::current_exception();
        s.full = true;
      }
      {
        std::lock_guard<std::mutex> g(stop_m);
        stop = true;
      }
      for (auto& other : slots) {
        std::lock_guard<std::mutex> lock(other.m);
        other.cv.notify_all();
      }
    }
  };
  std::vector<std::thread> threads;
  // whatever ends the loop (done, a worker's error, the caller's exception): stop and join
  struct Join {
    std::vector<std::thread>& threads;
    std::vector<Slot>& slots;
    std::mutex& stop_m;
    bool& stop;
    ~Join() {
      {
        std::lock_guard<std::mutex> g(stop_m);
        stop = true;
      }
      for (auto& s : slots) {
        std::lock_guard<std::mutex> lock(s.m);
        s.cv.notify_all();
      }
      for (auto& t : threads) t.join();
    }
  } join{threads, slots, stop_m, stop};
  for (std::size_t w = 0; w < n; ++w) threads.emplace_back(work, w);
  // frame k from worker k mod n, in order
  std::vector<std::uint8_t> frame;
  for (std::size_t k = 0; k < count; ++k) {
    Slot& s = slots[k % n];
    bool got = false;
    {
      std::unique_lock<std::mutex> lock(s.m);
      s.cv.wait(lock, [&] { return s.full || stopped(); });
      if (s.error) std::rethrow_exception(s.error);
      if (s.full) {
        frame.swap(s.pixels);
        s.full = false;
        got = true;
        s.cv.notify_all();
      }
    }
    if (!got) {
      // another worker failed (its error was recorded before the stop)
      for (auto& other : slots) {
        std::lock_guard<std::mutex> lock(other.m);
        if (other.error) std::rethrow_exception(other.error);
      }
      throw std::logic_error("render_frames: a renderer stopped without an error");
    }
    consume(k, frame);
  }
}

}  // namespace wirewave
