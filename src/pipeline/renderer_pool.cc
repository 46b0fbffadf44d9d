#include "pipeline/renderer_pool.h"

#include <algorithm>
#include <exception>

namespace gesture::pipeline {
namespace {

void Add(std::string& key, long value) { key += std::to_string(value) + ";"; }

}  // namespace

std::string RenderParamsKey(const render::RenderParams& params) {
  std::string key;
  Add(key, params.width);
  Add(key, params.height);
  Add(key, static_cast<long>(params.quality));
  key += params.camera + "\n";
  if (params.look) {
    const render::QualityLook& look = *params.look;
    key += "look ";
    for (long value :
         {static_cast<long>(look.shadows), static_cast<long>(look.shadow_size), static_cast<long>(look.shadow_lights),
          static_cast<long>(look.samples), static_cast<long>(look.reflection), static_cast<long>(look.skybox),
          static_cast<long>(look.slices), static_cast<long>(look.stacks), static_cast<long>(look.static_background)})
      Add(key, value);
  }
  return key;
}

RendererLease::RendererLease(std::unique_ptr<render::Renderer> renderer) : renderer_(std::move(renderer)) {}

RendererLease::~RendererLease() { Return(); }

RendererLease& RendererLease::operator=(RendererLease&& other) noexcept {
  if (this != &other) {
    Return();
    renderer_ = std::move(other.renderer_);
    pool_ = std::move(other.pool_);
    model_ = std::move(other.model_);
    key_ = std::move(other.key_);
    fresh_ = other.fresh_;
  }
  return *this;
}

void RendererLease::Return() {
  if (!renderer_) return;
  std::shared_ptr<RendererPool> pool = pool_.lock();
  // A renderer whose render threw may have stopped anywhere (its GL state included): not kept.
  if (pool && std::uncaught_exceptions() == 0) {
    renderer_->Reset();
    renderer_->Release();
    pool->Put(std::move(model_), std::move(key_), std::move(renderer_));
  }
  renderer_.reset();  // destroyed here: ~Renderer makes its context current on this thread to free it
  model_.reset();
}

RendererPool::~RendererPool() = default;

RendererLease RendererPool::Acquire(const std::shared_ptr<const sim::SimModel>& model,
                                    const render::RenderParams& params) {
  RendererLease lease;
  lease.key_ = RenderParamsKey(params);
  lease.model_ = model;
  lease.pool_ = weak_from_this();
  std::vector<std::unique_ptr<render::Renderer>> dropped;
  {
    std::lock_guard lock(mutex_);
    SetCurrentLocked(model, dropped);
    // The most recently returned: its memory is the likeliest to be warm.
    auto best = idle_.end();
    for (auto it = idle_.begin(); it != idle_.end(); ++it) {
      if (it->model == model && it->key == lease.key_ && (best == idle_.end() || it->returned > best->returned))
        best = it;
    }
    if (best != idle_.end()) {
      lease.renderer_ = std::move(best->renderer);
      lease.fresh_ = false;
      idle_.erase(best);
    }
  }
  dropped.clear();
  if (!lease.renderer_) lease.renderer_ = std::make_unique<render::Renderer>(*model, params);
  return lease;
}

void RendererPool::SetCurrent(const std::shared_ptr<const sim::SimModel>& model) {
  std::vector<std::unique_ptr<render::Renderer>> dropped;
  std::lock_guard lock(mutex_);
  SetCurrentLocked(model, dropped);
  // `dropped` is destroyed after the lock is released (declared before it).
}

void RendererPool::SetCurrentLocked(const std::shared_ptr<const sim::SimModel>& model,
                                    std::vector<std::unique_ptr<render::Renderer>>& dropped) {
  auto it = std::find_if(current_.begin(), current_.end(), [&](const Current& c) { return c.path == model->path(); });
  if (it == current_.end()) {
    current_.push_back({model->path(), model});
    return;
  }
  if (it->model.lock() == model) return;
  it->model = model;
  for (auto idle = idle_.begin(); idle != idle_.end();) {
    if (idle->model->path() == model->path() && idle->model != model) {
      dropped.push_back(std::move(idle->renderer));
      idle = idle_.erase(idle);
    } else {
      ++idle;
    }
  }
}

bool RendererPool::IsCurrentLocked(const std::shared_ptr<const sim::SimModel>& model) const {
  for (const Current& c : current_) {
    if (c.path == model->path()) return c.model.lock() == model;
  }
  return false;
}

void RendererPool::Put(std::shared_ptr<const sim::SimModel> model, std::string key,
                       std::unique_ptr<render::Renderer> renderer) {
  std::vector<std::unique_ptr<render::Renderer>> dropped;
  std::lock_guard lock(mutex_);
  if (!IsCurrentLocked(model)) {  // its scene was reloaded while it rendered
    dropped.push_back(std::move(renderer));
    return;
  }
  idle_.push_back({std::move(model), std::move(key), std::move(renderer), ++returns_});
  auto drop_oldest = [&](auto&& matches) {
    auto oldest = idle_.end();
    for (auto it = idle_.begin(); it != idle_.end(); ++it) {
      if (matches(*it) && (oldest == idle_.end() || it->returned < oldest->returned)) oldest = it;
    }
    dropped.push_back(std::move(oldest->renderer));
    idle_.erase(oldest);
  };
  const Idle& added = idle_.back();
  auto same_key = [model = added.model, key = added.key](const Idle& i) { return i.model == model && i.key == key; };
  while (std::count_if(idle_.begin(), idle_.end(), same_key) > params_.max_idle_per_key) drop_oldest(same_key);
  while (static_cast<int>(idle_.size()) > params_.max_idle) drop_oldest([](const Idle&) { return true; });
}

int RendererPool::idle() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(idle_.size());
}

}  // namespace gesture::pipeline
