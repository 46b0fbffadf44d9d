#include "studio/render_queue.h"

#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>

#include "core/error.h"

namespace gesture::studio {
namespace {

RenderRequest Request(const std::string& text) {
  RenderRequest r;
  r.text = text;
  return r;
}

// A runner the test releases job by job.
struct Gate {
  std::mutex mutex;
  std::condition_variable cv;
  int released = 0;
  void Release(int n = 1) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      released += n;
    }
    cv.notify_all();
  }
  void Pass() {
    std::unique_lock<std::mutex> lock(mutex);
    cv.wait(lock, [&] { return released > 0; });
    --released;
  }
};

bool WaitFor(const std::function<bool()>& done) {
  for (int i = 0; i < 500; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(RenderQueueTest, RunsJobsAndReportsEachStatus) {
  Gate gate;
  std::mutex mutex;
  std::vector<std::string> updates;
  RenderQueue queue(
      {.workers = 1, .max_queued = 4, .first_id = 5, .output_dir = "/tmp/q"},
      [&](JobRecord& r) {
        gate.Pass();
        if (r.request.text == "fail") throw Error("speech.voice", "no voice 'xx'", {.field = "voice"});
        r.result["timing"] = {{"summary", {{"pass", true}}}};
        r.files = {"timing.json"};
      },
      [&](const JobRecord& r) {
        std::lock_guard<std::mutex> lock(mutex);
        updates.push_back(std::to_string(r.id) + " " + JobStatusName(r.status));
      });
  const std::optional<int> ok = queue.Submit(Request("Hello."), "request");
  const std::optional<int> bad = queue.Submit(Request("fail"), "request");
  ASSERT_EQ(ok, 5);
  ASSERT_EQ(bad, 6);
  EXPECT_EQ(queue.Find(5)->folder, "/tmp/q/5");
  gate.Release(2);
  ASSERT_TRUE(WaitFor([&] { return queue.Find(6)->status == JobStatus::kFailed; }));
  const JobRecord done = *queue.Find(5);
  EXPECT_EQ(done.status, JobStatus::kDone);
  const nlohmann::json j = done.ToJson();
  EXPECT_EQ(j["status"], "done");
  EXPECT_EQ(j["timing"]["summary"]["pass"], true);
  EXPECT_EQ(j["files_url"], "/api/render/5/");
  EXPECT_TRUE(j["error"].is_null());
  const nlohmann::json failed = queue.Find(6)->ToJson();
  EXPECT_EQ(failed["error"]["id"], "gesture.speech.voice");
  EXPECT_EQ(failed["error"]["field"], "voice");
  EXPECT_TRUE(failed["timing"].is_null());
  // Each job's own updates come in order (the two jobs' interleave with the worker's timing).
  std::lock_guard<std::mutex> lock(mutex);
  std::vector<std::string> five, six;
  for (const std::string& u : updates) (u[0] == '5' ? five : six).push_back(u);
  EXPECT_EQ(five, (std::vector<std::string>{"5 queued", "5 running", "5 done"}));
  EXPECT_EQ(six, (std::vector<std::string>{"6 queued", "6 running", "6 failed"}));
}

TEST(RenderQueueTest, AFullQueueRefusesAndShutdownFailsTheWaitingJobs) {
  Gate gate;
  RenderQueue queue(
      {.workers = 1, .max_queued = 2, .output_dir = "/tmp/q"}, [&](JobRecord&) { gate.Pass(); }, nullptr);
  ASSERT_TRUE(queue.Submit(Request("a"), "request"));
  ASSERT_TRUE(WaitFor([&] { return queue.running() == 1; }));
  ASSERT_TRUE(queue.Submit(Request("b"), "request"));
  ASSERT_TRUE(queue.Submit(Request("c"), "file change: x.json"));
  EXPECT_FALSE(queue.Submit(Request("d"), "request"));  // 2 waiting: full
  EXPECT_TRUE(queue.HasQueued("file change"));
  EXPECT_EQ(queue.Recent(2).front().request.text, "c");
  std::thread releaser([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    gate.Release(3);
  });
  queue.Shutdown();
  releaser.join();
  EXPECT_EQ(queue.Find(1)->status, JobStatus::kDone);
  EXPECT_EQ(queue.Find(2)->status, JobStatus::kFailed);
  EXPECT_EQ(queue.Find(2)->error_id, "studio.shutdown");
  EXPECT_FALSE(queue.Submit(Request("e"), "request"));
}

}  // namespace
}  // namespace gesture::studio
