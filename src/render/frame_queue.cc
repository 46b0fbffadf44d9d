#include "render/frame_queue.h"

#include <chrono>

#include "core/error.h"

namespace gesture::render {

namespace {
using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }
}  // namespace

FrameQueue::FrameQueue(int capacity, Consumer consumer)
    : capacity_(static_cast<size_t>(capacity < 1 ? 1 : capacity)), consumer_(std::move(consumer)) {
  thread_ = std::thread([this] { Run(); });
}

FrameQueue::~FrameQueue() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    cancel_ = true;
    frames_.clear();
  }
  not_empty_.notify_all();
  not_full_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void FrameQueue::RethrowIfFailed() {
  if (failed_) std::rethrow_exception(error_);
}

void FrameQueue::Push(image::Image frame) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (closing_ || closed_) throw Error("render.queue_closed", "frame pushed after the frame queue was closed");
  RethrowIfFailed();
  if (frames_.size() >= capacity_) {
    const auto start = Clock::now();
    not_full_.wait(lock, [&] { return frames_.size() < capacity_ || failed_; });
    push_wait_s_ += Seconds(start);
    RethrowIfFailed();
  }
  frames_.push_back(std::move(frame));
  lock.unlock();
  not_empty_.notify_one();
}

void FrameQueue::Close() {
  std::unique_lock<std::mutex> lock(mutex_);
  if (closed_) return;
  closing_ = true;
  lock.unlock();
  not_empty_.notify_all();
  if (thread_.joinable()) thread_.join();
  lock.lock();
  closed_ = true;
  RethrowIfFailed();
}

void FrameQueue::Run() {
  for (;;) {
    image::Image frame;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      not_empty_.wait(lock, [&] { return !frames_.empty() || closing_ || cancel_; });
      if (cancel_ || frames_.empty()) return;  // cancelled, or closing with nothing left
      frame = std::move(frames_.front());
      frames_.pop_front();
    }
    not_full_.notify_one();
    const auto start = Clock::now();
    try {
      consumer_(frame);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      consumer_s_ += Seconds(start);
      failed_ = true;
      error_ = std::current_exception();
      frames_.clear();
      not_full_.notify_all();
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    consumer_s_ += Seconds(start);
    ++consumed_;
  }
}

int FrameQueue::consumed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return consumed_;
}

double FrameQueue::push_wait_seconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return push_wait_s_;
}

double FrameQueue::consumer_seconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return consumer_s_;
}

}  // namespace gesture::render
