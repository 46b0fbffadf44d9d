// The studio over real HTTP on 127.0.0.1 (an ephemeral port): the security answers, a render from request to
// served files, the queue's 503, and the live loop (a saved clip renders the last sentence again, announced on
// the event stream). Renders use the baseline model without video, so the whole file takes seconds.
#include "studio/studio_server.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include <atomic>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/file_util.h"
#include "core/paths.h"
#include "support/temp_dir.h"

namespace gesture::studio {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The test's sentence: the forced clip puts joy_high on "tiny", mid-sentence.
const char* kText = "The huge wave crashed on the <mark name=\"gesture:force clip=joy_high\"/>tiny boat.";

class StudioServerTest : public ::testing::Test {
 protected:
  void Start(StudioParams params = {}) {
    dir_ = testing::TempDir("studio");
    fs::copy(DataPath("animations"), dir_ + "/animations", fs::copy_options::recursive);
    params.host = "127.0.0.1";
    params.port = 0;
    params.output_dir = dir_ + "/renders";
    params.mapping = dir_ + "/animations/library.json";
    params.model = "baseline";
    params.log_requests = false;
    if (params.watch_poll_ms == 250) params.watch_poll_ms = 50;
    server_ = std::make_unique<StudioServer>(params);
    port_ = server_->Bind();
    thread_ = std::thread([this] { server_->Serve(); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
    client_->set_read_timeout(30, 0);
  }
  void TearDown() override {
    if (server_) server_->Stop();
    if (thread_.joinable()) thread_.join();
  }

  httplib::Result Post(const json& body, const std::string& path = "/api/render") {
    return client_->Post(path, body.dump(), "application/json");
  }
  // Polls a render until it is done or failed (at most 60 s).
  json WaitDone(int id) {
    for (int i = 0; i < 600; ++i) {
      const httplib::Result r = client_->Get("/api/render/" + std::to_string(id));
      if (r && r->status == 200) {
        const json j = json::parse(r->body);
        if (j["status"] == "done" || j["status"] == "failed") return j;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ADD_FAILURE() << "render " << id << " did not finish in 60 s";
    return {};
  }
  static std::string ErrorIdOf(const httplib::Result& r) {
    if (!r) return "(no answer)";
    try {
      return json::parse(r->body)["error"]["id"];
    } catch (...) {
      return "(not a JSON error) " + r->body;
    }
  }

  std::string dir_;
  std::unique_ptr<StudioServer> server_;
  int port_ = 0;
  std::thread thread_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(StudioServerTest, ServesThePageAndAnswersBadRequestsWithTheirIds) {
  Start();
  httplib::Result page = client_->Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<title>gesture studio</title>"), std::string::npos);
  EXPECT_EQ(client_->Get("/studio.js")->status, 200);
  const json status = json::parse(client_->Get("/api/status")->body);
  EXPECT_EQ(status["defaults"]["model"], "baseline");

  httplib::Result host = client_->Get("/api/status", {{"Host", "attacker.example:80"}});
  EXPECT_EQ(host->status, 403);
  EXPECT_EQ(ErrorIdOf(host), "gesture.studio.host");
  httplib::Result form = client_->Post("/api/render", "text=hi", "application/x-www-form-urlencoded");
  EXPECT_EQ(form->status, 415);
  EXPECT_EQ(ErrorIdOf(form), "gesture.studio.content_type");
  httplib::Result not_json = client_->Post("/api/render", "{\"text\": ", "application/json");
  EXPECT_EQ(not_json->status, 400);
  EXPECT_EQ(ErrorIdOf(not_json), "gesture.studio.json");
  // Invalid UTF-8 (a lone surrogate) is a JSON error too, and the answer stays valid JSON.
  httplib::Result surrogate = client_->Post("/api/render", "{\"text\": \"\xed\xa0\x80\"}", "application/json");
  EXPECT_EQ(surrogate->status, 400);
  EXPECT_EQ(ErrorIdOf(surrogate), "gesture.studio.json");
  httplib::Result unknown = Post({{"text", "Hi."}, {"emotion", "glee"}});
  EXPECT_EQ(unknown->status, 400);
  EXPECT_EQ(json::parse(unknown->body)["error"]["field"], "emotion");
  httplib::Result outside = Post({{"text", "Hi."}, {"mapping", "/etc/passwd"}});
  EXPECT_EQ(outside->status, 403);
  EXPECT_EQ(ErrorIdOf(outside), "gesture.studio.path");
  httplib::Result big = client_->Post("/api/render", std::string(2 << 20, ' '), "application/json");
  EXPECT_EQ(big->status, 413);
  EXPECT_EQ(ErrorIdOf(big), "gesture.studio.too_large");
  EXPECT_EQ(client_->Get("/etc/passwd")->status, 404);
  EXPECT_EQ(ErrorIdOf(client_->Get("/api/render/42")), "gesture.studio.not_found");
  httplib::Result del = client_->Delete("/api/render/1");
  EXPECT_EQ(del->status, 405);
  EXPECT_EQ(ErrorIdOf(del), "gesture.studio.method");
  httplib::Result clip = client_->Get("/api/clip?name=no_such_clip");
  EXPECT_EQ(clip->status, 404);
  EXPECT_EQ(ErrorIdOf(clip), "gesture.studio.clip");
}

TEST_F(StudioServerTest, RendersAndServesTheRendersFilesOnly) {
  Start();
  httplib::Result accepted =
      Post({{"text", "The huge wave crashed on the tiny boat."}, {"emotion", "joy"}, {"video", false}});
  ASSERT_TRUE(accepted);
  ASSERT_EQ(accepted->status, 202) << accepted->body;
  const int id = json::parse(accepted->body)["id"];
  const json done = WaitDone(id);
  ASSERT_EQ(done["status"], "done") << done.dump();
  EXPECT_FALSE(done["timing"]["gestures"].empty());
  EXPECT_EQ(done["request"]["emotion"], "joy");
  httplib::Result timing = client_->Get("/api/render/" + std::to_string(id) + "/timing.json");
  ASSERT_EQ(timing->status, 200);
  EXPECT_EQ(json::parse(timing->body), done["timing"]);  // the status carries timing.json itself
  EXPECT_EQ(timing->get_header_value("Content-Type"), "application/json");
  const std::string base = "/api/render/" + std::to_string(id) + "/";
  EXPECT_EQ(client_->Get(base + "video.mp4")->status, 404);  // rendered without video
  EXPECT_EQ(ErrorIdOf(client_->Get(base + "..%2F..%2F..%2Fetc%2Fpasswd")), "gesture.studio.path");
  EXPECT_EQ(ErrorIdOf(client_->Get(base + ".staging-1/timing.json")), "gesture.studio.path");
  // Outside the render folder through a link planted in it.
  fs::create_symlink("/etc/passwd", dir_ + "/renders/" + std::to_string(id) + "/passwd.json");
  EXPECT_EQ(ErrorIdOf(client_->Get(base + "passwd.json")), "gesture.studio.path");
}

TEST_F(StudioServerTest, ComparesTwoMappingsAndRendersAGridRow) {
  StudioParams params;
  params.roots = {testing::TempDir("studio") + "/mapping_b"};  // Start() empties the folder, the server makes it
  Start(params);
  // Side B: the same mapping with joy's high bin down to its first variant.
  fs::copy(dir_ + "/animations", dir_ + "/mapping_b", fs::copy_options::recursive);
  const std::string b = dir_ + "/mapping_b/library.json";
  json index = json::parse(ReadFile(b));
  index["name"] = "haru-b";
  index["clips"]["joy"]["high"] = json::array({index["clips"]["joy"]["high"][0]});
  testing::WriteBytes(b, index.dump(2));
  testing::WriteBytes(dir_ + "/elsewhere.json", index.dump(2));
  const json request = {
      {"kind", "compare"}, {"text", "The huge wave crashed."}, {"emotion", "joy"}, {"size", "160x120"}};
  json outside = request;
  outside["mapping_b"] = dir_ + "/elsewhere.json";
  EXPECT_EQ(ErrorIdOf(Post(outside)), "gesture.studio.path");
  json inside = request;
  inside["mapping_b"] = b;
  httplib::Result compare = Post(inside);
  ASSERT_EQ(compare->status, 202) << compare->body;
  const json done = WaitDone(json::parse(compare->body)["id"]);
  ASSERT_EQ(done["status"], "done") << done.dump();
  EXPECT_EQ(done["changes"]["mapping_b"], "haru-b");
  EXPECT_FALSE(done["timing_b"]["gestures"].empty());
  EXPECT_NE(std::find(done["files"].begin(), done["files"].end(), "side_by_side.mp4"), done["files"].end());

  httplib::Result grid =
      Post({{"kind", "grid"}, {"text", "The huge wave crashed."}, {"emotions", {"anger"}}, {"size", "160x120"}});
  ASSERT_EQ(grid->status, 202) << grid->body;
  const json cells = WaitDone(json::parse(grid->body)["id"]);
  ASSERT_EQ(cells["status"], "done") << cells.dump();
  ASSERT_EQ(cells["grid"]["cells"].size(), 3u);  // one row: anger x low, mid, high
  EXPECT_EQ(cells["grid"]["cells"][0]["emotion"], "anger");
  EXPECT_EQ(client_->Get("/api/render/" + std::to_string(cells["id"].get<int>()) + "/contact_sheet.png")->status, 200);
}

TEST_F(StudioServerTest, TheAPIStillAnswersWhileEveryEventStreamIsOpen) {
  Start();  // 8 streams at most, as many as httplib's default thread pool has threads
  std::atomic<bool> stop{false};
  std::vector<std::thread> streams;
  for (int i = 0; i < 8; ++i) {
    streams.emplace_back([&] {
      httplib::Client events("127.0.0.1", port_);
      events.set_read_timeout(15, 0);
      events.Get("/api/events", [&](const char*, size_t) { return !stop.load(); });
    });
  }
  client_->set_read_timeout(5, 0);
  for (int i = 0; i < 200; ++i) {  // until all 8 are connected (at most 10 s)
    httplib::Result status = client_->Get("/api/status");
    ASSERT_TRUE(status) << "no answer while the streams are open";
    if (json::parse(status->body)["event_streams"]["open"] == 8) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  httplib::Result ninth = client_->Get("/api/events");  // one more stream: refused at once
  ASSERT_TRUE(ninth);
  EXPECT_EQ(ninth->status, 503);
  EXPECT_EQ(ErrorIdOf(ninth), "gesture.studio.busy");
  for (int i = 0; i < 5; ++i) {
    httplib::Result status = client_->Get("/api/status");
    ASSERT_TRUE(status) << "no answer while the streams are open";
    EXPECT_EQ(status->status, 200);
  }
  stop = true;
  server_->Stop();  // ends the streams (their clients see the connection close)
  for (std::thread& t : streams) t.join();
}

TEST_F(StudioServerTest, AFullQueueAnswers503) {
  Start({.workers = 1, .max_queued = 1});
  int refused = 0;
  std::vector<int> ids;
  for (int i = 0; i < 4; ++i) {
    httplib::Result r = Post({{"text", "One two three."}, {"video", false}});
    ASSERT_TRUE(r);
    if (r->status == 503) {
      ++refused;
      EXPECT_EQ(ErrorIdOf(r), "gesture.studio.queue_full");
      EXPECT_EQ(r->get_header_value("Retry-After"), "2");
    } else {
      ids.push_back(json::parse(r->body)["id"]);
    }
  }
  EXPECT_GE(refused, 1);
  for (const int id : ids) EXPECT_EQ(WaitDone(id)["status"], "done");
}

TEST_F(StudioServerTest, ASavedClipRendersTheLastSentenceAgainAndTheEventStreamSaysSo) {
  Start();
  const int first = json::parse(Post({{"text", kText}, {"emotion", "joy"}, {"video", false}})->body)["id"];
  const json before = WaitDone(first);
  ASSERT_EQ(before["status"], "done") << before.dump();

  // Listen to the event stream until the re-render is announced as done.
  std::string stream;
  std::thread listener([&] {
    httplib::Client events("127.0.0.1", port_);
    events.set_read_timeout(20, 0);
    events.Get("/api/events", [&](const char* data, size_t size) {
      stream.append(data, size);
      return stream.find("\"status\":\"done\",\"trigger\":\"file change") == std::string::npos;
    });
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // connected before the save

  json clip = json::parse(client_->Get("/api/clip?name=joy_high")->body)["document"];
  // A preview checks an edit without writing it: beyond the limit, lint's issues; the file stays as it was.
  json too_far = clip;
  too_far["tracks"][0]["keys"][2]["value"] = 3.0;
  httplib::Result preview =
      client_->Post("/api/clip/preview", json{{"name", "joy_high"}, {"clip", too_far}}.dump(), "application/json");
  ASSERT_EQ(preview->status, 200) << preview->body;
  const json checked = json::parse(preview->body);
  EXPECT_FALSE(checked["valid"]);
  EXPECT_EQ(checked["issues"][0]["id"], "gesture.clip.position_limit");
  EXPECT_DOUBLE_EQ(checked["tracks"][0]["keys"][2][1].get<double>(), 3.0);
  EXPECT_EQ(json::parse(client_->Get("/api/clip?name=joy_high")->body)["document"], clip);
  clip["tracks"][0]["keys"][2]["time_s"] = 0.45;  // the neck's stroke 50 ms later in the clip
  clip["tracks"][0]["keys"][3]["time_s"] = 0.65;
  httplib::Result saved = client_->Put("/api/clip",
                                       json{{"name", "joy_high"}, {"clip", clip}, {"stroke_follows_peak", true}}.dump(),
                                       "application/json");
  ASSERT_EQ(saved->status, 200) << saved->body;
  listener.join();
  EXPECT_NE(stream.find("event: clip_saved"), std::string::npos) << stream;
  EXPECT_NE(stream.find("event: files_changed"), std::string::npos) << stream;

  const json renders = json::parse(client_->Get("/api/renders")->body)["renders"];
  ASSERT_GE(renders.size(), 2u);
  const json after = WaitDone(renders[0]["id"]);
  EXPECT_EQ(after["trigger"], "file change: " + dir_ + "/animations/joy_high.json");
  // The stroke sync point moved 50 ms into the clip: the scheduler starts the clip 50 ms earlier, less the change
  // of its calibrated actuator lag (the edited curve is measured again), so the stroke stays on its word.
  auto tiny = [&](const json& render) {
    const json timeline =
        json::parse(client_->Get("/api/render/" + std::to_string(render["id"].get<int>()) + "/timeline.json")->body);
    for (const json& g : timeline["gestures"])
      if (g["word"] == "tiny") return g;
    return json();
  };
  const json old_gesture = tiny(before), new_gesture = tiny(after);
  ASSERT_FALSE(old_gesture.is_null());
  ASSERT_FALSE(new_gesture.is_null());
  EXPECT_EQ(new_gesture["clip"], "joy_high");
  const double lag_change = new_gesture["stroke_lag_ms"].get<double>() - old_gesture["stroke_lag_ms"].get<double>();
  EXPECT_NEAR(new_gesture["start_ms"].get<double>(), old_gesture["start_ms"].get<double>() - 50.0 - lag_change, 0.5);
  EXPECT_DOUBLE_EQ(new_gesture["planned_stroke_ms"].get<double>(), old_gesture["planned_stroke_ms"].get<double>());
  for (const json& g : after["timing"]["gestures"])
    if (g["word"] == "tiny") EXPECT_EQ(g["band"], "tight");
}

}  // namespace
}  // namespace gesture::studio
