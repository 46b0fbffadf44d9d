#include "studio/event_hub.h"

#include <gtest/gtest.h>

#include <thread>

namespace gesture::studio {
namespace {

using std::chrono::milliseconds;

TEST(EventHubTest, NumbersEventsAndReturnsThoseAfterASeq) {
  EventHub hub;
  hub.Publish("render", {{"id", 1}});
  hub.Publish("files_changed", {{"files", {"a.json"}}});
  const std::vector<StudioEvent> all = hub.WaitAfter(0, milliseconds(0));
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].seq, 1u);
  EXPECT_EQ(all[1].type, "files_changed");
  const std::vector<StudioEvent> later = hub.WaitAfter(1, milliseconds(0));
  ASSERT_EQ(later.size(), 1u);
  EXPECT_EQ(later[0].seq, 2u);
  EXPECT_EQ(hub.last_seq(), 2u);
}

TEST(EventHubTest, FormatsOneServerSentEvent) {
  const StudioEvent e{.seq = 7, .type = "render", .data = {{"id", 3}, {"status", "done"}}};
  EXPECT_EQ(e.ToSse(), "id: 7\nevent: render\ndata: {\"id\":3,\"status\":\"done\"}\n\n");
}

TEST(EventHubTest, WaitReturnsEmptyAfterTheTimeoutAndWakesOnPublish) {
  EventHub hub;
  EXPECT_TRUE(hub.WaitAfter(0, milliseconds(20)).empty());
  std::thread publisher([&] {
    std::this_thread::sleep_for(milliseconds(30));
    hub.Publish("render", {{"id", 1}});
  });
  const auto start = std::chrono::steady_clock::now();
  const std::vector<StudioEvent> events = hub.WaitAfter(0, milliseconds(5000));
  publisher.join();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_LT(std::chrono::steady_clock::now() - start, milliseconds(4000));
}

TEST(EventHubTest, KeepsOnlyTheNewestEventsAndCloseWakesWaiters) {
  EventHub hub(3);
  for (int i = 0; i < 5; ++i) hub.Publish("render", {{"id", i}});
  const std::vector<StudioEvent> kept = hub.WaitAfter(0, milliseconds(0));
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_EQ(kept.front().seq, 3u);
  std::thread closer([&] {
    std::this_thread::sleep_for(milliseconds(20));
    hub.Close();
  });
  EXPECT_TRUE(hub.WaitAfter(5, milliseconds(5000)).empty());
  closer.join();
  EXPECT_TRUE(hub.closed());
  hub.Publish("render", {});  // ignored once closed
  EXPECT_EQ(hub.last_seq(), 5u);
}

}  // namespace
}  // namespace gesture::studio
