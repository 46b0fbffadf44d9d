// Warmed renderers kept between renders (RenderResources::AcquireRenderer): making one (OSMesa and MuJoCo's render
// contexts, the static background, llvmpipe compiling its shaders on the first frame) costs about a third of a
// short draft render. A renderer is handed out as a lease; when the lease ends it is reset (Renderer::Reset), its
// context released from that thread, and kept for the next render of the same scene and render parameters.
//
//   RendererLease lease = pool->Acquire(model, job.render);
//   if (lease.fresh()) lease->WarmUpAndRelease();   // made for this lease
//   lease->Render(state);                           // on any one thread at a time
//   // lease destroyed on the thread that rendered last: back to the pool
//
// Thread-safe. A renderer renders on one thread at a time and may move between threads (Render makes its context
// current); the lease must end on the thread that used the renderer last, so that its context is current nowhere
// when another thread gets it. A lease that ends during stack unwinding (the render failed or was interrupted)
// destroys its renderer instead of keeping it.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "render/renderer.h"
#include "sim/sim.h"

namespace gesture::pipeline {

class RendererPool;

class RendererLease {
 public:
  RendererLease() = default;
  // A renderer of no pool: destroyed with the lease.
  explicit RendererLease(std::unique_ptr<render::Renderer> renderer);
  ~RendererLease();
  RendererLease(RendererLease&& other) noexcept = default;
  RendererLease& operator=(RendererLease&& other) noexcept;
  RendererLease(const RendererLease&) = delete;
  RendererLease& operator=(const RendererLease&) = delete;

  render::Renderer* get() const { return renderer_.get(); }
  render::Renderer* operator->() const { return renderer_.get(); }
  render::Renderer& operator*() const { return *renderer_; }
  explicit operator bool() const { return renderer_ != nullptr; }
  // Made for this lease (not warmed up yet), rather than a pooled one.
  bool fresh() const { return fresh_; }

 private:
  friend class RendererPool;
  void Return();

  std::unique_ptr<render::Renderer> renderer_;
  std::weak_ptr<RendererPool> pool_;  // a lease may outlive its pool: its renderer is then destroyed
  std::shared_ptr<const sim::SimModel> model_;
  std::string key_;
  bool fresh_ = true;
};

struct RendererPoolParams {
  int max_idle_per_key = 2;  // the studio renders on 2 threads
  int max_idle = 8;          // over all keys: a grid of several sizes or cameras keeps the latest
};

// The key of render parameters: equal only for equal parameters (size, camera, quality and look).
std::string RenderParamsKey(const render::RenderParams& params);

class RendererPool : public std::enable_shared_from_this<RendererPool> {
 public:
  explicit RendererPool(RendererPoolParams params = {}) : params_(params) {}
  ~RendererPool();
  RendererPool(const RendererPool&) = delete;
  RendererPool& operator=(const RendererPool&) = delete;

  // An idle renderer made for `model` with `params` (reset, context released), else a new one (fresh()). Throws
  // what render::Renderer's constructor throws. Marks `model` the current one of its scene path (SetCurrent).
  RendererLease Acquire(const std::shared_ptr<const sim::SimModel>& model, const render::RenderParams& params);
  // `model` is the scene path's model from now on: idle renderers of another model of that path are destroyed,
  // and those in use are destroyed when their lease ends.
  void SetCurrent(const std::shared_ptr<const sim::SimModel>& model);
  int idle() const;

 private:
  friend class RendererLease;
  struct Idle {
    std::shared_ptr<const sim::SimModel> model;
    std::string key;
    std::unique_ptr<render::Renderer> renderer;
    std::uint64_t returned = 0;  // order of return, for dropping the oldest
  };
  struct Current {
    std::string path;
    std::weak_ptr<const sim::SimModel> model;
  };
  // Under `mutex_`: moves the renderers to drop into `dropped` (destroyed outside the lock).
  void SetCurrentLocked(const std::shared_ptr<const sim::SimModel>& model,
                        std::vector<std::unique_ptr<render::Renderer>>& dropped);
  bool IsCurrentLocked(const std::shared_ptr<const sim::SimModel>& model) const;
  void Put(std::shared_ptr<const sim::SimModel> model, std::string key, std::unique_ptr<render::Renderer> renderer);

  RendererPoolParams params_;
  mutable std::mutex mutex_;
  std::vector<Idle> idle_;
  std::vector<Current> current_;
  std::uint64_t returns_ = 0;
};

}  // namespace gesture::pipeline
