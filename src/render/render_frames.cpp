// Frames drawn by several renderers at once, handed on in frame order: llvmpipe leaves part of
// each core idle while one context clears, resolves and reads back, so two contexts keep both
// cores busy. Each frame is drawn alone by one renderer, so the bytes do not depend on how many.
// The renderers live in a pool whose threads make their GL contexts (and have llvmpipe compile
// its code) as soon as the pool exists, so that start-up can overlap other work.
#include <algorithm>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "mesa_environment.h"
#include "wirewave/render.h"

namespace wirewave {

namespace {
// one worker's hand-over place: the frame it drew last, until the caller has taken it
struct Slot {
  std::vector<std::uint8_t> pixels;
  bool full = false;
  std::exception_ptr error;
};

// a frame of one triangle and an empty HUD: drawing it has llvmpipe compile the code the side
// views' frames use (the shader, multisampling and resolve, no depth buffer); the 3-D view's
// depth test is compiled at its first frame (a second warm-up frame would slow the simulation it
// runs beside, for a view the report does not draw)
DrawList warm_up_frame(int width, int height) {
  DrawList d;
  d.width = width;
  d.height = height;
  d.triangles = {{0, 0, 0.5f, 0}, {1, 0, 0.5f, 0}, {0, 1, 0.5f, 0}};
  return d;
}
}  // namespace

int frame_workers() { return static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 4u)); }

struct RendererPool::Impl {
  int width = 0, height = 0;
  // everything below is guarded by m; cv announces every change (a job, a frame drawn or taken,
  // a worker done, the end)
  std::mutex m;
  std::condition_variable cv;
  std::uint64_t job = 0;  // counts render() calls: a worker starts a job when it changes
  std::size_t count = 0;
  const std::function<DrawList(std::size_t)>* build = nullptr;
  bool stop = false;      // the job is abandoned: a worker's error or the caller's exception
  bool shutdown = false;  // the pool is going away
  std::size_t busy = 0;   // workers still inside the current job
  std::vector<Slot> slots;
  std::vector<std::thread> threads;

  // the end: every worker told, and joined (each renderer is destroyed in the thread that made it)
  void end() {
    {
      std::lock_guard<std::mutex> lock(m);
      shutdown = true;
    }
    cv.notify_all();
    for (auto& t : threads) t.join();
  }

  // worker w: its renderer, then frames w, w + n, ... of each job
  void work(std::size_t w) {
    const std::size_t n = slots.size();
    std::unique_ptr<FrameRenderer> renderer;
    std::exception_ptr start_error;  // reported by every job, as the frames cannot be drawn
    try {
      renderer = std::make_unique<FrameRenderer>(width, height);
      renderer->render(warm_up_frame(width, height));
    } catch (...) {
      start_error = std::current_exception();
    }
    std::uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(m);
    for (;;) {
      cv.wait(lock, [&] { return shutdown || job != seen; });
      if (shutdown) return;
      seen = job;
      std::exception_ptr error = start_error;
      std::vector<std::uint8_t> drawn;  // the frame, copied out of the renderer outside the lock
      for (std::size_t k = w; !error && k < count && !stop; k += n) {
        lock.unlock();
        try {
          drawn = renderer->render((*build)(k));
        } catch (...) {
          error = std::current_exception();
        }
        lock.lock();
        if (error) break;
        cv.wait(lock, [&] { return !slots[w].full || stop; });
        if (stop) break;
        slots[w].pixels.swap(drawn);
        slots[w].full = true;
        cv.notify_all();
      }
      // an error is recorded before the stop, so the caller, whichever slot it waits on, finds it
      if (error) {
        slots[w].error = error;
        slots[w].full = true;
        stop = true;
      }
      --busy;
      cv.notify_all();
    }
  }
};

RendererPool::RendererPool(int width_px, int height_px, int workers) : impl_(std::make_unique<Impl>()) {
  Impl& p = *impl_;
  p.width = width_px;
  p.height = height_px;
  set_mesa_environment();  // here, before the threads: setenv is not safe beside other threads
  p.slots.resize(static_cast<std::size_t>(std::max(1, workers)));
  try {
    for (std::size_t w = 0; w < p.slots.size(); ++w) p.threads.emplace_back([&p, w] { p.work(w); });
  } catch (...) {
    p.end();  // a thread that could not start: the ones that did are ended, not left running
    throw;
  }
}

RendererPool::~RendererPool() { impl_->end(); }

int RendererPool::width_px() const { return impl_->width; }
int RendererPool::height_px() const { return impl_->height; }

void RendererPool::render(std::size_t count, const std::function<DrawList(std::size_t)>& build,
                          const std::function<void(std::size_t, const std::vector<std::uint8_t>&)>& consume) {
  if (count == 0) return;
  Impl& p = *impl_;
  const std::size_t n = p.slots.size();
  std::unique_lock<std::mutex> lock(p.m);
  p.count = count;
  p.build = &build;
  p.stop = false;
  p.busy = n;
  for (auto& s : p.slots) s = Slot{};
  ++p.job;
  p.cv.notify_all();
  // whatever ends the loop (done, a worker's error, the caller's exception): stop the job and wait
  // until no worker is inside it (they use `build`)
  struct Finish {
    Impl& p;
    std::unique_lock<std::mutex>& lock;
    ~Finish() {
      if (!lock.owns_lock()) lock.lock();
      p.stop = true;
      p.cv.notify_all();
      p.cv.wait(lock, [&] { return p.busy == 0; });
    }
  } finish{p, lock};
  // frame k from worker k mod n, in order
  std::vector<std::uint8_t> frame;
  for (std::size_t k = 0; k < count; ++k) {
    Slot& s = p.slots[k % n];
    p.cv.wait(lock, [&] { return s.full || p.stop; });
    if (s.error) std::rethrow_exception(s.error);
    if (!s.full) {
      // another worker failed (its error was recorded before the stop)
      for (const auto& other : p.slots)
        if (other.error) std::rethrow_exception(other.error);
      throw std::logic_error("RendererPool: a renderer stopped without an error");
    }
    frame.swap(s.pixels);
    s.full = false;
    p.cv.notify_all();
    lock.unlock();
    consume(k, frame);
    lock.lock();
  }
}

void render_frames(int width, int height, std::size_t count, int workers,
                   const std::function<DrawList(std::size_t)>& build,
                   const std::function<void(std::size_t, const std::vector<std::uint8_t>&)>& consume) {
  if (count == 0) return;
  RendererPool pool(width, height,
                    static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(1, workers)), count)));
  pool.render(count, build, consume);
}

}  // namespace wirewave
