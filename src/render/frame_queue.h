// A bounded queue of frames drained by one consumer thread, so that whoever produces the frames (the render
// loop) does not wait for whoever takes them (the pipe to ffmpeg) except when the queue is full. Frames reach
// the consumer in the order they were pushed. An exception thrown by the consumer stops it; the next Push, or
// Close, rethrows it on the producer's thread (frames still queued are dropped).
//
//   FrameQueue queue(4, [&](const image::Image& frame) { WriteAll(fd, frame.rgb); });
//   for (...) queue.Push(renderer.Render(state));   // blocks only while 4 frames wait
//   queue.Close();                                  // waits until every frame was consumed
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

#include "image/image.h"

namespace gesture::render {

class FrameQueue {
 public:
  using Consumer = std::function<void(const image::Image& frame)>;

  // capacity >= 1 frames wait at most (more are refused by blocking Push). Starts the consumer thread.
  FrameQueue(int capacity, Consumer consumer);
  // Without Close: drops what is still queued, waits for the frame being consumed, and joins. A consumer that
  // can block forever (a pipe nobody reads) must be unblocked first (close or kill the other end).
  ~FrameQueue();
  FrameQueue(const FrameQueue&) = delete;
  FrameQueue& operator=(const FrameQueue&) = delete;

  // Blocks while the queue is full. Rethrows the consumer's exception; throws Error "render.queue_closed" after
  // Close.
  void Push(image::Image frame);
  // Waits until every pushed frame was consumed, joins the thread, and rethrows the consumer's exception if it
  // failed. Calling it again does nothing.
  void Close();

  int consumed() const;              // frames the consumer finished
  double push_wait_seconds() const;  // how long Push blocked on a full queue, in total
  double consumer_seconds() const;   // how long the consumer ran, in total (its busy time)

 private:
  void Run();
  void RethrowIfFailed();  // with mutex_ held

  const size_t capacity_;
  Consumer consumer_;
  mutable std::mutex mutex_;
  std::condition_variable not_full_, not_empty_;
  std::deque<image::Image> frames_;
  bool closing_ = false;  // no more frames; drain what is queued
  bool cancel_ = false;   // stop without draining
  bool closed_ = false;   // Close returned (or threw)
  bool failed_ = false;
  std::exception_ptr error_;
  int consumed_ = 0;
  double push_wait_s_ = 0.0, consumer_s_ = 0.0;
  std::thread thread_;
};

}  // namespace gesture::render
