#include "render/frame_queue.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "core/error.h"

namespace gesture::render {
namespace {

image::Image Numbered(int n) {
  image::Image image(2, 2);
  image.rgb[0] = static_cast<uint8_t>(n & 0xff);
  image.rgb[1] = static_cast<uint8_t>(n >> 8);
  return image;
}
int NumberOf(const image::Image& image) { return image.rgb[0] | (image.rgb[1] << 8); }

TEST(FrameQueueTest, DeliversEveryFrameInOrderThroughASlowConsumer) {
  std::vector<int> seen;  // only the consumer thread writes it until Close returns
  FrameQueue queue(2, [&](const image::Image& frame) {
    if (seen.size() % 7 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    seen.push_back(NumberOf(frame));
  });
  for (int i = 0; i < 300; ++i) queue.Push(Numbered(i));
  queue.Close();
  ASSERT_EQ(seen.size(), 300u);
  for (int i = 0; i < 300; ++i) EXPECT_EQ(seen[static_cast<size_t>(i)], i);
  EXPECT_EQ(queue.consumed(), 300);
  EXPECT_GT(queue.consumer_seconds(), 0.0);
  queue.Close();  // again: nothing happens
  EXPECT_THROW(queue.Push(Numbered(0)), Error);
}

TEST(FrameQueueTest, HoldsAtMostItsCapacity) {
  std::atomic<bool> release{false};
  std::atomic<int> started{0};
  FrameQueue queue(3, [&](const image::Image&) {
    ++started;
    while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  std::atomic<int> pushed{0};
  std::thread producer([&] {
    for (int i = 0; i < 10; ++i) {
      queue.Push(Numbered(i));
      ++pushed;
    }
  });
  // One frame in the consumer's hands, three queued: the fifth Push blocks until the consumer moves on.
  for (int i = 0; i < 200 && pushed < 4; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(started, 1);
  EXPECT_EQ(pushed, 4);
  release = true;
  producer.join();
  queue.Close();
  EXPECT_EQ(queue.consumed(), 10);
  EXPECT_GT(queue.push_wait_seconds(), 0.0);
}

TEST(FrameQueueTest, ConsumerFailureReachesTheProducer) {
  FrameQueue queue(2, [&](const image::Image& frame) {
    if (NumberOf(frame) == 5) throw Error("video.write", "pipe closed");
  });
  bool thrown = false;
  try {
    for (int i = 0; i < 1000; ++i) queue.Push(Numbered(i));
  } catch (const Error& e) {
    thrown = true;
    EXPECT_EQ(e.id(), "video.write");
  }
  if (!thrown) {
    try {
      queue.Close();
      FAIL() << "Close must rethrow the consumer's error";
    } catch (const Error& e) {
      EXPECT_EQ(e.id(), "video.write");
    }
  } else {
    EXPECT_THROW(queue.Close(), Error);
  }
  EXPECT_EQ(queue.consumed(), 5);
}

TEST(FrameQueueTest, DestroyedWithoutCloseDropsWhatIsQueued) {
  std::atomic<int> consumed{0};
  {
    FrameQueue queue(8, [&](const image::Image&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      ++consumed;
    });
    for (int i = 0; i < 8; ++i) queue.Push(Numbered(i));
  }
  EXPECT_LT(consumed.load(), 8);
}

}  // namespace
}  // namespace gesture::render
